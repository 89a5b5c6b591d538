"""The realtime_controller executable: live parameters checked against the whole rig, a reset, a signal that ends
the run early with its bag and an exit code that says so; `run --pacing realtime` through it."""

from __future__ import annotations

import json
import signal
import subprocess
import sys

from ros.helpers import ROOT, SCENARIOS, env_for, stop, wait_until

# R1 + the 150 Hz valve at 1 ms (a law designed for the period): the loop takes a fifth of the CPU it takes at 0.2 ms,
# so the shell and the tools answer promptly on a busy 2-core machine
PROFILES = [arg for name in ("sensors/realistic", "valve/realistic", "tuning/realistic", "tuning/valve-realistic")
            for arg in ("--params-file", str(ROOT / "config" / f"{name}.yaml"))] + ["-p", "control_period:=0.001"]


def _cli(domain: int, *argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "hydraulic_loading", *argv], env=env_for(domain),
                          capture_output=True, text=True, timeout=120)


def test_live_parameters_reset_and_an_early_end(tmp_path, domain):
    bag = tmp_path / "rt"
    cmd = [sys.executable, "-m", "hydraulic_loading.nodes.realtime_controller", "--ros-args", "--params-file",
           str(SCENARIOS / "constant_force.yaml"), *PROFILES, "-p", "duration:=100.0", "-p", f"bag_path:={bag}",
           "-p", "monitor_rate:=50.0"]
    proc = subprocess.Popen(cmd, env=env_for(domain), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        assert wait_until(lambda: _cli(domain, "param", "get", "realtime_controller", "duration").returncode == 0, 30)
        wait = ("--timeout", "30")  # the loop takes a core at realtime priority: the shell may answer late under load
        refused = _cli(domain, "param", "set", "realtime_controller", "inner.classical.position_integral", "40.0", *wait)
        accepted = _cli(domain, "param", "set", "realtime_controller", "outer.scheduled.bandwidth", "100.0", *wait)
        startup = _cli(domain, "param", "set", "realtime_controller", "hardware", "topics", *wait)
        # a client of the domain: no protection setting, no reset (the operator lock)
        widen_ros = _cli(domain, "param", "set", "realtime_controller", "safety.contact_force_high", "10000000.0", *wait)
        tighten_ros = _cli(domain, "param", "set", "realtime_controller", "safety.contact_force_high", "2500.0", *wait)
        reset_ros = _cli(domain, "reset", "--ros", "--node", "realtime_controller", *wait)
        # the operator channel (the rig's user on its machine): within the envelope fixed at the test's start
        widen = _cli(domain, "operator", "set", "realtime_controller", "safety.contact_force_high", "10000000.0", *wait)
        off = _cli(domain, "operator", "set", "realtime_controller", "safety.enforce", "false", *wait)
        unlock = _cli(domain, "operator", "set", "realtime_controller", "safety.operator_lock", "false", *wait)
        tighten = _cli(domain, "operator", "set", "realtime_controller", "safety.contact_force_high", "2500.0", *wait)
        high = _cli(domain, "param", "get", "realtime_controller", "safety.contact_force_high", *wait)
        got = _cli(domain, "param", "get", "realtime_controller", "outer.scheduled.bandwidth", *wait)
        reset = _cli(domain, "reset", "--node", "realtime_controller", *wait)
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=60)
    finally:
        stop(proc)
    # one authority holds the whole configuration: the integral is refused against the valve and the period
    assert "Setting parameter failed" in refused.stderr and "no position gain" in refused.stderr, refused.stderr
    assert accepted.stdout.strip() == "Set parameter successful", accepted.stderr
    assert "at start" in startup.stderr
    assert got.stdout.strip() == "Double value is: 100.0"
    for attempt in (widen_ros, tighten_ros):
        assert "Setting parameter failed" in attempt.stderr and "operator lock" in attempt.stderr, attempt.stderr
    assert reset_ros.returncode == 2 and "operator lock" in reset_ros.stderr, reset_ros.stderr
    # the test's envelope is fixed at its start: not even the operator widens a limit or switches a protection off
    assert "tightened, not widened" in widen.stderr and "cannot be switched off" in off.stderr
    assert "cannot be switched off" in unlock.stderr
    assert tighten.stdout.strip() == "Set parameter successful", tighten.stderr
    assert high.stdout.strip() == "Double value is: 2500.0"
    assert reset.returncode == 0 and "reset sent" in reset.stdout, reset.stderr
    # SIGINT: the loop nulled the valve and wrote its bag; the exit code says the run ended early
    assert proc.returncode == 3, out[-2000:]
    assert "ended early" in out and "Traceback" not in out
    summary = json.loads((bag / "metrics.json").read_text())
    rt = summary["realtime"]
    assert rt["stop_reason"] == "stopped by request" and rt["ticks"] > 200
    assert (bag / "bag" / "metadata.yaml").is_file()
    # every protection-relevant attempt is in the log with who asked
    assert out.count("operator: set safety.contact_force_high") >= 4 and "from the operator channel, pid" in out
    assert "operator: reset from a ROS client (~/reset): refused" in out


def test_run_with_realtime_pacing_runs_the_realtime_controller(tmp_path, domain):
    # at 1 ms with the law designed for it: at 0.2 ms a busy 2-core machine can be late 5 periods in a row, which
    # the overrun policy rightly unloads before contact
    p = _cli(domain, "run", "constant_force", "--pacing", "realtime", "--duration", "0.5", "--control-period", "0.001",
             "--set", "inner.law=classical", "--json", "--out", str(tmp_path / "o"))
    assert p.returncode in (0, 5), p.stderr[-2000:]
    s = json.loads(p.stdout)
    rt = s["realtime"]
    assert rt["hardware"] == "simulated" and rt["ticks"] + rt["skipped_samples"] == 500
    assert (p.returncode == 5) == (s["safety_action"] in ("hold", "unload"))
    assert s["headline"]["impact_velocity_m_s"] is not None
    assert (tmp_path / "o" / "run" / "bag" / "metadata.yaml").is_file() and ROOT.is_dir()


def test_a_stopped_shell_costs_the_loop_nothing(tmp_path, domain):
    """SIGSTOP of the ROS shell for 3 s: the loop process runs on to its end (its snapshots are dropped, counted)."""
    import os
    import time

    bag = tmp_path / "rt"
    cmd = [sys.executable, "-m", "hydraulic_loading.nodes.realtime_controller", "--ros-args", "--params-file",
           str(SCENARIOS / "constant_force.yaml"), *PROFILES, "-p", "duration:=6.0", "-p", f"bag_path:={bag}"]
    proc = subprocess.Popen(cmd, env=env_for(domain), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        assert wait_until(lambda: _cli(domain, "param", "get", "realtime_controller", "duration").returncode == 0, 30)
        os.kill(proc.pid, signal.SIGSTOP)
        time.sleep(3.0)
        os.kill(proc.pid, signal.SIGCONT)
        out, _ = proc.communicate(timeout=60)
    finally:
        stop(proc)
    rt = json.loads((bag / "metrics.json").read_text())["realtime"]
    assert rt["stop_reason"] is None and rt["ticks"] + rt["skipped_samples"] == 6000, out[-1500:]
    assert proc.returncode in (0, 5), out[-1500:]
