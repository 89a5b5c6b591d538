"""The bench simulator's pacing and flow control (nodes.bench_pacing), without ROS."""

import math

from hydraulic_loading.nodes.bench_pacing import PacingStats, RealtimeTicks, RecorderFlow, Watch, lockstep_watch


def test_the_slowest_recorder_governs_and_the_bench_resumes_at_half_the_window():
    flow = RecorderFlow(window=100)
    assert not flow.ready and flow.recorded == -1  # no recorder yet
    flow.status("bag", 50)
    flow.status("collector", 10)
    assert flow.ready and flow.recorded == 10
    assert not flow.pause(110) and flow.pause(111)  # 101 samples ahead of the slowest
    assert not flow.resume(111)
    flow.status("collector", 61)
    assert flow.recorded == 50 and flow.resume(100) and not flow.paused  # within half the window


def test_no_window_never_pauses():
    assert not RecorderFlow(window=0).pause(10**9)


def test_the_lockstep_watch_waits_resends_twice_then_nulls_and_ends_without_controllers():
    assert lockstep_watch(0.5, 1.0, 0, False) == Watch.WAIT
    assert lockstep_watch(1.5, 1.0, 0, False) == Watch.RESEND
    assert lockstep_watch(1.5, 1.0, 1, False) == Watch.RESEND
    assert lockstep_watch(1.5, 1.0, 2, False) == Watch.VALVE_NULL
    assert lockstep_watch(1.5, 1.0, 0, True) == Watch.END


def test_a_realtime_tick_takes_this_samples_command_else_holds_then_nulls():
    stats = PacingStats()
    ticks = RealtimeTicks(1e-3, stale_periods=3, stats=stats)
    assert ticks.voltage(0.0, 5, (5, 2.0), 0.0) == 2.0
    assert ticks.voltage(0.0, 6, (5, 2.0), 2.0) == 2.0 and ticks.voltage(0.0, 7, (5, 2.0), 2.0) == 2.0
    assert ticks.voltage(2e-3, 8, (5, 2.0), 2.0) == 0.0  # stale 3 periods: valve null
    assert stats.misses == 3 and stats.overruns == 1
    assert ticks.voltage(0.0, 9, (9, -1.0), 0.0) == -1.0  # a fresh command ends the staleness


def test_the_latency_percentiles_and_the_diagnostic_values():
    stats = PacingStats()
    assert math.isnan(stats.latency(0.5))
    stats.latencies.extend([1e-4 * i for i in range(1, 101)])
    assert stats.latency(0.5) == 1e-4 * 51 and stats.latency(0.99) == 1e-4 * 100
    values = dict(stats.values("realtime", 3, 10, 1.5))
    assert values["pacing"] == "realtime" and values["steps_total"] == "10" and values["run_wall_s"] == "1.5"
