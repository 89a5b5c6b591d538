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


def test_a_procedure_that_does_not_end_in_time_exits_6_and_a_bad_file_exits_2_in_one_line(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(SHORT)
    proc = _cli("simulate", "constant_force", "--procedure", str(path), "--duration", "0.2")
    assert proc.returncode == 6 and "did not end within the run's 0.2 s" in proc.stderr
    path.write_text(SHORT.replace("frequency: 20", "frequency: -20"))
    proc = _cli("simulate", "constant_force", "--procedure", str(path))
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "steps[1].cycles.frequency: must be > 0 (got -20)" in proc.stderr
