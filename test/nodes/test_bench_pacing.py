"""The bench simulator's pacing and flow control (nodes.bench_pacing), without ROS."""

import math

from hydraulic_loading.core.config import RigConfig
from hydraulic_loading.core.stages import BenchStage
from hydraulic_loading.hardware.simulated import SimulatedHardware
from hydraulic_loading.nodes.bench_pacing import (
    PacingStats,
    RealtimeTicks,
    RecorderFlow,
    WallClockBench,
    Watch,
    lockstep_watch,
)

T = 2e-4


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


def _wall(steps: int = 100, stale: int = 3) -> WallClockBench:
    cfg = RigConfig().with_values({"duration": steps * T})
    bench = BenchStage(cfg.plant, cfg.sensors, cfg.valve, cfg.fault, T)
    stats = PacingStats()
    return WallClockBench(SimulatedHardware.around(bench), steps, RealtimeTicks(T, stale, stats), stats)


def test_the_wall_clock_bench_integrates_the_periods_a_late_tick_passed_and_skips_their_samples():
    wall = _wall()
    assert wall.read(0).sample.time == 0.0
    assert wall.due(0.6 * T, 0) is None  # the timer ran early: sample 1 is not due
    assert wall.due(1.0 * T, 0) == 1 and wall.stats.misses == 0  # no controller yet: valve null, nothing missed
    wall.read(1)
    wall = _wall()
    wall.read(0)
    wall.command(0.3 * T, 0, 1.0)
    assert wall.due(1.1 * T, 0) == 1 and wall.stats.skipped == 0 and wall.stats.misses == 0
    assert wall.read(1).sample.time == T
    assert wall.due(4.2 * T, 1) == 4  # 3 periods late: samples 2 and 3 integrated, not published
    assert wall.stats.skipped == 2 and wall.stats.overruns == 1 and wall.stats.misses == 1  # sample 1 unanswered
    assert wall.read(4).sample.time == 4 * T and wall.hw.bench.k == 4
    assert wall.due(200 * T, 4) == 100  # the end: the samples after the last published one up to it are skipped
    assert wall.stats.skipped == 2 + 94


def test_a_command_acts_from_when_it_came_and_a_stale_one_nulls_the_valve():
    early, late = _wall(), _wall()
    for w, at in ((early, 0.0), (late, 0.5 * T)):
        w.read(0)
        w.command(at, 0, 5.0)
        w.due(1.0 * T, 0)
        w.read(1)
    # half a period less of the open valve: the piston has gained less speed
    assert 0.0 < late.hw.bench.plant.velocity < early.hw.bench.plant.velocity
    wall = _wall(stale=3)
    wall.read(0)
    wall.command(0.0, 0, 5.0)
    for k in range(1, 5):
        wall.due(k * T + 1e-9, k - 1)
        wall.read(k)
    assert wall.held == 0.0 and wall.stats.misses == 3  # samples 1-3 got no command: null from the third
    assert wall.hw._held == 0.0 or wall.hw._writes[-1][1] == 0.0


def test_a_command_older_than_the_one_in_force_is_not_applied():
    wall = _wall()
    wall.read(0)
    wall.command(0.1 * T, 0, 2.0)
    assert wall.due(1.0 * T, 0) == 1
    wall.read(1)
    wall.command(1.1 * T, 1, 3.0)
    wall.command(1.2 * T, 0, 2.0)  # a copy of an older command (a monitor republishing it) arrives late
    assert wall.latest == (1, 3.0) and wall.stats.stale_commands == 1
    assert wall.hw._writes[-1] == (1.1 * T, 3.0)
