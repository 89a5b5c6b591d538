"""A procedure on the node graph: it ends the run where it ends offline, with the same numbers and status."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hydraulic_loading.bags.reader import open_bag, recorded_procedure
from hydraulic_loading.cli.common import procedure_overrides
from hydraulic_loading.runs.graph import run_on_graph
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario

PROCEDURE = """
name: graph
max_duration: 5.0
steps:
  - {ramp: {level: 500, duration: 0.1}}
  - {cycles: {mean: 500, amplitude: 100, frequency: 20, count: 4, taper_in: 1}}
  - {dwell: {duration: 0.05}, end: [{force_below: -1.0e+6, action: next}]}
"""


def test_a_procedure_ends_the_graph_run_as_offline_and_its_status_is_recorded(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(PROCEDURE)
    overrides = procedure_overrides(str(path), {})
    config, scenario = load_scenario("constant_force", overrides)
    ref = simulate(config)
    run = run_on_graph(config, scenario, overrides, "lockstep", True, tmp_path / "out", record=True)
    assert ref.extra["procedure"]["ended"] == "completed" and ref.ran_s == pytest.approx(0.1 + 0.25 + 0.05, abs=1e-3)
    assert run.extra["ended_early_at_s"] is None and len(run.series["time"]) == len(ref.series["time"])
    assert np.max(np.abs(run.series["force"] - ref.series["force"])) <= 1e-6
    got, want = run.extra["procedure"], ref.extra["procedure"]
    for key in ("state", "step", "steps", "cycles", "measured_cycles", "reversals", "ended"):
        assert got[key] == want[key], key
    recorded = recorded_procedure(open_bag(Path(run.extra["bag"])))
    assert recorded["ended"] == "completed" and recorded["cycle_records"] == len(ref.cycle_log) == 4
    for (_, *want), got in zip(ref.cycle_log, open_bag(Path(run.extra["bag"])).decoded("/rig/cycle_records"),
                               strict=True):
        assert np.allclose(list(got.position), want, rtol=1e-9, atol=1e-6)


def test_a_killed_graph_run_resumes_from_its_checkpoint(tmp_path):
    """SIGKILL of the whole composed rig in the middle of a block, then `run --resume`: the impedance controller
    restores the procedure (and its tare) at its start, and every programmed cycle is counted once."""
    import json
    import os
    import signal
    import subprocess
    import sys
    import time

    from ros.helpers import ROOT, env_for

    path = tmp_path / "p.yaml"
    path.write_text("max_duration: 10.0\nsteps:\n  - {ramp: {level: 500, duration: 0.3}}\n"
                    "  - {cycles: {mean: 500, amplitude: 100, frequency: 20, count: 40}}\n"
                    "  - {ramp: {level: 0, duration: 0.3}}\n")
    env = {k: v for k, v in env_for(0).items() if k != "ROS_DOMAIN_ID"}
    base = [sys.executable, "-m", "hydraulic_loading", "run", "constant_force", "--composed", "--procedure", str(path)]
    first = tmp_path / "first"
    proc = subprocess.Popen([*base, "--out", str(first)], env=env, cwd=ROOT, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    saved: dict = {}
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            saved = json.loads((first / "checkpoint.json").read_text())
        except (FileNotFoundError, json.JSONDecodeError):
            saved = {}
        if saved.get("index") == 1 and saved.get("last_full", 0) >= 5:
            break
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)  # the run tool and the rig's process with it
    proc.wait()
    assert saved.get("index") == 1 and 5 <= saved["last_full"] < 40, saved
    second = tmp_path / "second"
    done = subprocess.run([*base, "--resume", str(first), "--out", str(second)], env=env, cwd=ROOT,
                          capture_output=True, text=True, timeout=180)
    assert done.returncode == 0, done.stderr[-2000:]
    p = json.loads((second / "metrics.json").read_text())["procedure"]
    assert p["ended"] == "completed" and p["cycles"] == 40
