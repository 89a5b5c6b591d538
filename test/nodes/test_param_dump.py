"""`param dump` writes what `ros2 param dump` writes: each node starts again from its own dump, and dumps the same."""

from __future__ import annotations

import subprocess
import sys

import pytest
import yaml
from ros.helpers import SCENARIOS, env_for, node_process, wait_until


def _param(domain: int, *argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "hydraulic_loading", "param", *argv], env=env_for(domain),
                          capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize("node", ["impedance_controller", "position_controller", "bench_simulator", "rbf_observer"])
def test_a_node_restarts_from_its_own_dump(tmp_path, domain, node):
    first, second = tmp_path / "first.yaml", tmp_path / "second.yaml"
    args = ["--params-file", str(SCENARIOS / "sine.yaml"), "-p", "wait_for_graph:=false"]
    with node_process(node, domain, args):
        assert wait_until(lambda: _param(domain, "dump", node, str(first)).returncode == 0, 30)
    doc = yaml.safe_load(first.read_text())  # PyYAML reads it back to the same types
    values = doc[f"/rig/{node}"]["ros__parameters"]
    assert all(not isinstance(v, str) or not v.startswith("array(") for v in _leaves(values))
    with node_process(node, domain, ["--params-file", str(first)]) as proc:
        ok = wait_until(lambda: _param(domain, "dump", node, str(second)).returncode == 0, 30)
        assert ok, proc.stdout.read() if proc.poll() is not None else "no answer"
    assert second.read_text() == first.read_text()


def _leaves(d: dict) -> list:
    out = []
    for v in d.values():
        out += _leaves(v) if isinstance(v, dict) else [v]
    return out
