"""An operator's requests to a running procedure on the graph: refused with the reason when the procedure cannot take
them, acted on at the next sample when it can, and every one in the bag's /diagnostics; its programme cannot be
swapped under it by a parameter change."""

from __future__ import annotations

import json
import subprocess
import sys

from ros.helpers import ROOT, env_for, wait_until

PROCEDURE = """
max_duration: 60.0
steps:
  - {name: approach, ramp: {level: 300, duration: 0.2}}
  - {name: wait, dwell: {}, end: [{operator: true}]}
  - {name: load, cycles: {mean: 300, amplitude: 50, frequency: 5, count: 10}}
"""


def _cli(domain: int, *argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "hydraulic_loading", *argv], env=env_for(domain),
                          capture_output=True, text=True, timeout=60, cwd=ROOT)


def test_end_step_hold_and_resume_from_the_operator_channel(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text(PROCEDURE)
    env = {k: v for k, v in env_for(0).items() if k != "ROS_DOMAIN_ID"}  # the run takes a free domain of its own
    run = subprocess.Popen([sys.executable, "-m", "hydraulic_loading", "run", "constant_force", "--composed",
                            "--procedure", str(path), "--out", str(tmp_path / "o")],
                           env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = run.stderr.readline() if run.stderr is not None else ""  # "running in ROS_DOMAIN_ID=N (...)"
        assert "ROS_DOMAIN_ID=" in first, first
        domain = int(first.split("ROS_DOMAIN_ID=", 1)[1].split()[0])
        answers: list[subprocess.CompletedProcess[str]] = []
        # until the dwell: "has no operator end condition" (exit 1), or no channel yet (exit 2)
        assert wait_until(lambda: answers.append(_cli(domain, "procedure", "end-step")) or answers[-1].returncode == 0,
                          60, 0.2), [a.stderr for a in answers[-3:]]
        refused = [a for a in answers if a.returncode == 1]
        assert all("has no operator end condition" in a.stderr or "is waiting" in a.stderr for a in refused)
        resume_early = _cli(domain, "procedure", "resume")  # nothing is held
        assert resume_early.returncode == 1 and "cannot resume" in resume_early.stderr
        swap = _cli(domain, "param", "set", "impedance_controller", "spectrum.level", "5.0", "--timeout", "30")
        assert "Setting parameter failed" in swap.stderr and "is running" in swap.stderr, swap.stderr
        held = _cli(domain, "procedure", "hold")
        assert held.returncode == 0, held.stderr
        resumed = _cli(domain, "procedure", "resume")
        assert resumed.returncode == 0, resumed.stderr
        _, err = run.communicate(timeout=120)
    finally:
        run.kill()
    assert run.returncode == 0, err[-2000:]
    summary = json.loads((tmp_path / "o" / "metrics.json").read_text())
    assert summary["procedure"]["ended"] == "completed" and summary["procedure"]["cycles"] == 10
    analyzed = json.loads(_cli(domain, "analyze", str(tmp_path / "o" / "bag"), "--json").stdout)
    requests = [e["request"] for e in analyzed["operator_events"] if e["accepted"]]
    assert requests == ["procedure end_step", "procedure hold", "procedure resume"]
