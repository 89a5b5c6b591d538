"""`simulate --procedure`: how it ends (exit codes), its summary, its bag and `analyze` of the bag."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHORT = """
name: short
max_duration: 2.0
steps:
  - {ramp: {level: 400, duration: 0.1}}
  - {cycles: {mean: 400, amplitude: 100, frequency: 20, count: 5}}
"""


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hydraulic_loading", *args], capture_output=True, text=True,
                          cwd=ROOT, timeout=300)


def test_a_procedure_ends_the_run_and_its_bag_and_report_say_how(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(SHORT)
    proc = _cli("simulate", "constant_force", "--procedure", str(path), "--json", "--out", str(tmp_path / "o"))
    assert proc.returncode == 0, proc.stderr
    s = json.loads(proc.stdout)
    assert s["procedure"]["ended"] == "completed" and s["procedure"]["cycles"] == 5
    assert abs(s["ran_s"] - 0.35) < 1e-3 and s["duration_s"] == 2.0
    a = _cli("analyze", str(tmp_path / "o" / "bag"), "--json")
    assert a.returncode == 0, a.stderr
    got = json.loads(a.stdout)
    assert got["procedure"]["ended"] == "completed" and got["procedure"]["cycles"] == 5.0
    assert got["rainflow"]["programme_cycles"] == 5.0 and got["planned_duration_s"] == got["duration_s"]
    assert got["procedure"]["cycle_records"] == 5  # one per full-amplitude cycle


def test_a_procedure_that_does_not_end_in_time_exits_6_and_a_bad_file_exits_2_in_one_line(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(SHORT)
    proc = _cli("simulate", "constant_force", "--procedure", str(path), "--duration", "0.2")
    assert proc.returncode == 6 and "did not end within the run's 0.2 s" in proc.stderr
    path.write_text(SHORT.replace("frequency: 20", "frequency: -20"))
    proc = _cli("simulate", "constant_force", "--procedure", str(path))
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "steps[1].cycles.frequency: must be > 0 (got -20)" in proc.stderr


RESUME = """
name: resume
max_duration: 20.0
steps:
  - {ramp: {level: 600, duration: 0.5}}
  - {cycles: {mean: 600, amplitude: 200, frequency: 10, count: 60}}
  - {ramp: {level: 0, duration: 0.5}}
"""


def test_sigkill_mid_block_then_resume_counts_every_programmed_cycle_once(tmp_path):
    import os
    import signal
    import time

    path = tmp_path / "p.yaml"
    path.write_text(RESUME)
    first = tmp_path / "first"
    proc = subprocess.Popen([sys.executable, "-m", "hydraulic_loading", "simulate", "constant_force", "--procedure",
                             str(path), "--sensors", "realistic", "--out", str(first)], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ck = first / "checkpoint.json"
    deadline = time.monotonic() + 240
    saved: dict = {}
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            saved = json.loads(ck.read_text())  # never torn: written beside and renamed
        except (FileNotFoundError, json.JSONDecodeError):
            saved = {}
        if saved.get("index") == 1 and saved.get("last_full", 0) >= 10:  # in the middle of the block
            break
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert saved.get("index") == 1 and 10 <= saved["last_full"] < 60, saved
    second = tmp_path / "second"
    done = _cli("simulate", "constant_force", "--procedure", str(path), "--sensors", "realistic", "--resume",
                str(first), "--out", str(second), "--json")
    assert done.returncode == 0, done.stderr
    p = json.loads(done.stdout)["procedure"]
    assert p["ended"] == "completed" and p["cycles"] == 60  # every programmed cycle once
    # the measured force's rainflow continues the one before the kill: the 60 cycles of 400 N, the ramps' halves
    # and the restart's unload and reload (the bench restarts from rest)
    assert 60.0 <= p["measured_cycles"] <= 62.0
    other = tmp_path / "other.yaml"
    other.write_text(RESUME.replace("count: 60", "count: 70"))
    refused = _cli("simulate", "constant_force", "--procedure", str(other), "--resume", str(first))
    assert refused.returncode == 2 and "another procedure file" in refused.stderr
    ck.write_text('{"version": 1, "digest": ')  # a torn file (not ours: ours are never torn)
    torn = _cli("simulate", "constant_force", "--procedure", str(path), "--resume", str(first))
    assert torn.returncode == 2 and "not valid JSON" in torn.stderr and torn.stderr.count("\n") == 1
