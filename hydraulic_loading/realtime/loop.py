"""A fixed-rate control loop with absolute deadlines (ros2_control's controller_manager update loop).

Tick k is due at t_k = k T_s after activation. The loop sleeps until shortly before t_k, spins to it, then
``read`` -> ``ControlCore.step`` -> ``write``, and hands the tick to the recorder after the command is out. A tick
whose command is written after t_k+1 is a **deadline miss**; when the loop wakes after t_k+1 it skips to the
newest due tick (the hardware sampled on without it: **skipped samples**). A hardware interface that
``paces_the_loop`` (its device is the timing master) times the loop instead: ``read`` blocks until its next sample
and the command is due one period after that sample came. The **overrun policy** trips the
supervisor's action when ``overrun_misses`` ticks in a row miss, or one read comes ``stall_time`` or more after
the previous one (a stall, detected at the first read after it): the action is in force from the next tick. Garbage collection is
kept out of the loop (collected before, disabled during).
"""

from __future__ import annotations

import gc
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..core.bench.plant import GroundTruth
from ..core.control.force.controller import OuterOutput
from ..core.control.position.law import ValveCommand
from ..core.control.position.observer import StateEstimate
from ..core.loop import ControlCore, StepRecord
from ..core.params import ACTION_CHOICES, param
from ..hardware.interface import HardwareError, HardwareSample, SystemInterface
from ..series import row

_NO_TRUTH = GroundTruth(*([float("nan")] * 8))


@dataclass(frozen=True)
class LoopParams:
    """The realtime loop's own settings (ROS parameters ``realtime.*``)."""

    spin_margin: float = param(5e-5, "sleep until this long before a deadline, then spin to it", "s", 0.0, 0.01)
    overrun_misses: int = param(5, "this many consecutive deadline misses trip the overrun action", "", 1, 10**6)
    stall_time: float = param(0.01, "a read this long after the previous one (a stalled loop) trips the overrun "
                              "action", "s", 1e-4, 10.0)
    overrun_action: str = param("unload", "action on an overrun (a late or stalled control loop)",
                                choices=ACTION_CHOICES)
    priority: int = param(50, "SCHED_FIFO priority of the loop where the OS permits it (0: normal scheduling)",
                          "", 0, 99)


@dataclass(frozen=True)
class ShellParams:
    """The realtime controller's own node parameters (beside every node's)."""

    hardware: str = param("simulated", "hardware interface: simulated, topics, or a driver's entry-point name")
    monitor_rate: float = param(100.0, "publish the loop's newest tick on the contract's topics at this rate", "Hz",
                                0.1, 1e4)
    bag_path: str = param("", "write the run as a bag into this new directory when it ends (empty: no bag)")
    exit_at_end: bool = param(True, "exit when the run's duration is reached")


def tick_row(hs: HardwareSample, out: OuterOutput, est: StateEstimate, valve: ValveCommand) -> tuple[float, ...] | None:
    """One controlled tick as a series row (the truth NaN where the hardware does not know it; None for a dropout)."""
    sample = hs.raw or hs.sample
    if sample is None:
        return None
    return row(StepRecord(sample, hs.truth or _NO_TRUTH, out, est, valve))


TickHandler = Callable[[int, HardwareSample, OuterOutput, StateEstimate, ValveCommand], None]


@dataclass
class LoopStats:
    """What the loop held: times in s relative to each tick's deadline."""

    period: float
    ticks: int = 0
    misses: int = 0
    skipped_samples: int = 0
    max_consecutive_misses: int = 0
    overrun_trips: int = 0
    wall_time: float = 0.0
    latency: list[float] = field(default_factory=list)  # sample in -> command out: the controller's own delay
    lateness: list[float] = field(default_factory=list)  # read start - deadline (wake-up jitter)
    cycle: list[float] = field(default_factory=list)  # read start -> write done, the hardware's calls included

    def summary(self) -> dict[str, Any]:
        def pct(values: list[float], q: float) -> float | None:
            return float(np.percentile(values, q)) if values else None

        due = self.ticks + self.skipped_samples
        return {
            "period_s": self.period,
            "ticks": self.ticks,
            "ticks_due": due,
            "on_time_pct": 100.0 * (self.ticks - self.misses) / due if due else None,
            "deadline_misses": self.misses,
            "deadline_miss_pct": 100.0 * self.misses / self.ticks if self.ticks else None,
            "skipped_samples": self.skipped_samples,
            "max_consecutive_misses": self.max_consecutive_misses,
            "overrun_trips": self.overrun_trips,
            "rate_held_hz": (self.ticks - self.misses) / self.wall_time if self.wall_time > 0 else None,
            "latency_p50_s": pct(self.latency, 50), "latency_p99_s": pct(self.latency, 99),
            "latency_max_s": max(self.latency) if self.latency else None,
            "cycle_p50_s": pct(self.cycle, 50), "cycle_p99_s": pct(self.cycle, 99),
            "jitter_p50_s": pct(self.lateness, 50), "jitter_p99_s": pct(self.lateness, 99),
            "jitter_max_s": max(self.lateness) if self.lateness else None,
        }


def warm_up(core: ControlCore, steps: int = 200) -> None:
    """Step a copy of the control stages on a sample at rest before the clock starts, so the first ticks do not pay
    for first calls (caches, the observer's and filters' discretisation): measured, the first tick cost 0.5-1.4 ms,
    5 late ticks in a row at 1 ms tripped the overrun policy at start."""
    import copy

    from ..core.bench.plant import SensorSample

    ghost = copy.deepcopy(core)
    rest = SensorSample(0.0, 0.0, 0.0, 0.0, 0.0)
    for k in range(steps):
        ghost.step(k * core.dt, rest)


def set_realtime_priority(priority: int) -> bool:
    """SCHED_FIFO at ``priority`` for this thread, if the OS permits (root or CAP_SYS_NICE); True if set."""
    if priority <= 0:
        return False
    import os

    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except (PermissionError, OSError):
        return False
    return True


class FixedRateLoop:
    """``run(duration)`` -> LoopStats; ``clock`` and ``sleep`` are injectable (tests drive a virtual clock)."""

    def __init__(self, hardware: SystemInterface, core: ControlCore, params: LoopParams | None = None,
                 on_tick: TickHandler | None = None, clock: Callable[[], float] = time.perf_counter,
                 sleep: Callable[[float], None] = time.sleep) -> None:
        self.hw = hardware
        self.core = core
        self.params = params or LoopParams()
        self.on_tick = on_tick
        self.clock = clock
        self.sleep = sleep
        self.period = core.dt
        self.stats = LoopStats(self.period)
        self.stop_reason: str | None = None  # None: ran to its end
        self.should_stop: Callable[[], bool] = lambda: False

    def _overrun(self, t: float, what: str, periods: int) -> None:
        sup = self.core.outer_stage.supervisor
        before = len(sup.trips)
        sup.trip(t, "overrun", float(periods), float(self.params.overrun_misses), self.params.overrun_action,
                 sup.cycles_at(t), f"control loop {what} for {periods} periods")
        self.stats.overrun_trips += len(sup.trips) - before

    def run(self, duration: float) -> LoopStats:
        T = self.period
        n = int(round(duration / T))
        hw, core, st, p = self.hw, self.core, self.stats, self.params
        clock, sleep, margin = self.clock, self.sleep, p.spin_margin
        lat, late, cyc = st.latency, st.lateness, st.cycle
        warm_up(core)
        gc.collect()
        enabled = gc.isenabled()
        gc.disable()
        hw.activate(0.0)  # before the clock starts: a driver may wait for its device here
        paced = bool(getattr(hw, "paces_the_loop", False))  # the device's clock: its samples time the loop
        t0 = clock()
        k, run_misses = 0, 0
        try:
            while k < n:
                deadline = k * T
                if not paced:
                    now = clock() - t0
                    if deadline - now > margin:
                        sleep(deadline - now - margin)
                    while clock() - t0 < deadline:
                        pass
                t_read = clock() - t0
                try:
                    hs = hw.read(t_read)
                except HardwareError as exc:
                    self.stop_reason = f"hardware read failed: {exc}"
                    break
                t_sample = clock() - t0
                if paced:  # the deadline is one period after the sample came
                    deadline = t_read = t_sample
                if hs.periods > 1:
                    st.skipped_samples += hs.periods - 1
                    k += hs.periods - 1  # the hardware sampled on: control the newest sample
                    core.skip(hs.periods - 1)
                    if hs.periods * T >= p.stall_time - 1e-12:
                        self._overrun(k * T, "stalled", hs.periods)
                c = core.step(k * T, hs.sample)
                valve = c.valve
                try:
                    hw.write(clock() - t0, valve.voltage)
                except HardwareError as exc:
                    self.stop_reason = f"hardware write failed: {exc}"
                    break
                t_done = clock() - t0
                lat.append(t_done - t_sample)
                late.append(t_read - deadline)
                cyc.append(t_done - t_read)
                st.ticks += 1
                if t_done > (deadline + T if paced else (k + 1) * T):
                    st.misses += 1
                    run_misses += 1
                    st.max_consecutive_misses = max(st.max_consecutive_misses, run_misses)
                    if run_misses == p.overrun_misses:
                        self._overrun(k * T, "late", run_misses)
                else:
                    run_misses = 0
                if self.on_tick is not None:
                    self.on_tick(k, hs, c.outer, c.estimate, valve)
                k += 1
                if core.stopped:
                    self.stop_reason = f"safety stop: {core.outer_stage.supervisor.trips[-1].message}" \
                        if core.outer_stage.supervisor.trips else "safety stop"
                    break
                if core.finished:
                    break  # the procedure ended, and the run with it (no stop_reason: it ran to its end)
                if self.should_stop():
                    self.stop_reason = "stopped by request"
                    break
        finally:
            try:
                hw.write(clock() - t0, 0.0)
            except HardwareError:
                pass
            t_end = clock() - t0
            try:
                hw.deactivate(t_end)
            finally:
                st.wall_time = t_end
                if enabled:
                    gc.enable()
        return st


__all__ = ["FixedRateLoop", "LoopParams", "LoopStats", "ShellParams", "set_realtime_priority", "tick_row"]
