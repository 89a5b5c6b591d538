"""Parameters the ROS way on the graph (issue 11): start-time and live cross-node guardrails, `param` output
in ros2 param's shape, dump -> load round trip, foreign names in one line."""

from __future__ import annotations

import subprocess
import sys
import threading
import time

from hydraulic_loading.graph_run import run_on_graph
from hydraulic_loading.scenarios import load_scenario

from .helpers import SCENARIOS, env_for, node_process


def test_a_node_started_alone_checks_its_full_configuration(domain):
    """position_controller holds inner.k_* but not the observer: it still refuses a period beyond the limit."""
    with node_process("position_controller", domain, ["--params-file", str(SCENARIOS / "constant_force.yaml"),
                                                      "-p", "control_period:=0.0004"]) as proc:
        out, _ = proc.communicate(timeout=30)
    assert proc.returncode == 2 and "stability limit" in out


def _param(domain: int, *argv: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hydraulic_loading", "param", *argv], env=env_for(domain),
                          capture_output=True, text=True, timeout=60)


def test_live_guardrails_param_output_and_dump_load(tmp_path):
    over = {"duration": 2.0}
    config, path = load_scenario("constant_force", over)
    got: dict[str, subprocess.CompletedProcess] = {}
    dump = tmp_path / "pc.yaml"

    def tuner(domain: int) -> None:
        def work() -> None:
            time.sleep(1.0)
            got["bandwidth"] = _param(domain, "set", "rbf_observer", "observer.bandwidth", "50000.0")
            got["k1"] = _param(domain, "set", "position_controller", "inner.k_1", "100000.0")
            got["get"] = _param(domain, "get", "position_controller", "inner.k_1")
            got["foreign"] = _param(domain, "get", "position_controller", "plant.specimen_stiffness")
            got["describe"] = _param(domain, "describe", "position_controller", "inner.k_3")
            got["list"] = _param(domain, "list")
            got["dump"] = _param(domain, "dump", "position_controller", str(dump))
            got["load"] = _param(domain, "load", "position_controller", str(dump))
        threading.Thread(target=work, daemon=True).start()

    res = run_on_graph(config, path, over, "lockstep", True, None, on_start=tuner)
    for key in ("bandwidth", "k1"):  # refused with the reason, the run goes on
        assert got[key].returncode == 2 and "stability limit" in got[key].stderr, got[key].stderr
    assert got["get"].stdout.strip() == "Double value is: 1000.0"  # unchanged
    assert got["foreign"].returncode == 2 and got["foreign"].stderr.count("\n") == 1
    assert "Traceback" not in got["foreign"].stderr
    d = got["describe"].stdout
    assert d.startswith("Parameter name: inner.k_3\n  Type: double\n  Description:") and "Min value: 1.0" in d
    listed = got["list"].stdout
    assert "/rig/position_controller:\n  control_period\n" in listed and "\n  inner.k_1\n" in listed
    assert got["dump"].returncode == 0 and dump.read_text().startswith("/rig/position_controller:\n  ros__parameters:")
    assert got["load"].returncode == 0, got["load"].stdout + got["load"].stderr
    assert "Set parameter inner.k_1 successful" in got["load"].stdout
    assert res.series["force"][-1] > 900.0 and res.extra["trips"] == []  # nothing changed the run
