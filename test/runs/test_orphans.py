"""A run tool killed with SIGKILL leaves no node behind (its children die with it: PR_SET_PDEATHSIG)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _children(pid: int) -> list[int]:
    out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True).stdout.split()
    return [int(p) for p in out]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = Path(f"/proc/{pid}/stat")
    return not (stat.is_file() and stat.read_text().rsplit(")", 1)[1].split()[0] == "Z")


def test_the_nodes_die_with_a_killed_run_tool(tmp_path):
    tool = subprocess.Popen([sys.executable, "-m", "hydraulic_loading", "run", "constant_force", "--duration", "100",
                             "--no-record", "--json"], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        nodes: list[int] = []
        while time.monotonic() < deadline and len(nodes) < 4:
            time.sleep(0.2)
            nodes = _children(tool.pid)
        assert len(nodes) >= 4, nodes
    finally:
        tool.send_signal(signal.SIGKILL)
        tool.wait()
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and any(_alive(p) for p in nodes):
        time.sleep(0.2)
    left = [p for p in nodes if _alive(p)]
    for p in left:
        os.kill(p, signal.SIGKILL)
    assert not left, f"orphans left running: {left}"
