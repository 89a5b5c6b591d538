"""`hydraulic-loading realtime` as a user types it: the summary says what the loop held, the exit code how it ended."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "hydraulic_loading", *args], capture_output=True, text=True,
                          timeout=120)


@pytest.mark.slow
def test_a_realtime_run_accounts_for_every_tick_and_its_exit_code_says_how_it_ended():
    # at 1 ms: at 0.2 ms a busy 2-core machine (the suite beside it) can be late 5 periods in a row, which the
    # overrun policy rightly unloads before the specimen is reached
    p = _cli("realtime", "constant_force", "--duration", "0.5", "--control-period", "0.001", "--set", "inner.law=classical",
             "--json")
    s = json.loads(p.stdout)
    rt = s["realtime"]
    assert rt["hardware"] == "simulated" and rt["period_s"] == 1e-3
    assert rt["ticks"] + rt["skipped_samples"] == rt["ticks_due"] == 500 or rt["stop_reason"]
    assert 0.0 <= rt["on_time_pct"] <= 100.0 and rt["latency_p50_s"] < 1e-3
    expected = 3 if rt["stop_reason"] else (5 if s["safety_action"] in ("hold", "unload") else 0)
    assert p.returncode == expected, (p.returncode, p.stderr)
    assert s["headline"]["impact_velocity_m_s"] is not None  # the specimen was reached on the wall clock


def test_an_unknown_hardware_interface_is_one_line_and_exit_2():
    p = _cli("run", "constant_force", "--pacing", "realtime", "--hardware", "nope", "--duration", "0.1")
    assert p.returncode == 2
    assert "unknown hardware interface 'nope'" in p.stderr and len(p.stderr.strip().splitlines()) == 1
