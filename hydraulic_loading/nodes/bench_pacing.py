"""The bench simulator's pacing and flow control, apart from its ROS shell (no rclpy here).

    lockstep   each sample waits for its valve command; no command within ``lockstep_timeout``: the sample is
               sent again, twice, then the valve is nulled for that step; a controller that left the graph ends
               the run. With a recorder (``recorder_window`` > 0) the bench pauses while the slowest recorder
               lags more than the window and resumes once it is within half of it.
    realtime   the plant runs on the wall clock; a tick every period publishes the newest sample. Without a command
               for the previous sample the last command is held (a miss), and after ``stale_periods`` ticks the
               valve is nulled (the valve driver's safe action). A tick that comes more than a period late is
               counted (the rate was not held), and the samples it passed are counted as skipped.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from enum import StrEnum

from ..hardware.interface import HardwareSample
from ..hardware.simulated import SimulatedHardware


@dataclass(slots=True)
class PacingStats:
    """What the pacing counts (published on /diagnostics)."""

    misses: int = 0  # realtime: ticks without a command for their sample
    overruns: int = 0  # realtime: ticks more than a period behind their schedule
    resends: int = 0  # lockstep: samples sent again
    stale_commands: int = 0  # steps run on a stale or null command
    skipped: int = 0  # realtime: samples the bench's late timer integrated past without publishing them
    latencies: deque[float] = field(default_factory=lambda: deque(maxlen=5000))  # sample -> its command, s

    def summary(self, k: int, run_wall: float) -> str:
        """The run's last log line."""
        return (f"run complete: {k} steps in {run_wall:.2f} s ({k / max(run_wall, 1e-9):.0f} steps/s), "
                f"{self.misses} deadline misses, {self.overruns} overruns, {self.resends} resends, "
                f"{self.stale_commands} stale commands, {self.skipped} skipped samples, sample -> command latency "
                f"p50 {self.latency(0.5) * 1e6:.0f} us, p99 {self.latency(0.99) * 1e6:.0f} us")

    def values(self, pacing: str, k: int, steps: int, run_wall: float) -> list[tuple[str, str]]:
        """The /diagnostics key-values of the pacing."""
        return [(key, str(v)) for key, v in (
            ("pacing", pacing), ("step", k), ("steps_total", steps), ("deadline_misses", self.misses),
            ("overruns", self.overruns), ("resends", self.resends), ("stale_commands", self.stale_commands),
            ("samples_skipped", self.skipped),
            ("latency_p50_s", f"{self.latency(0.5):.6g}"), ("latency_p99_s", f"{self.latency(0.99):.6g}"),
            ("run_wall_s", f"{run_wall:.6g}"))]

    def latency(self, q: float) -> float:
        lat = sorted(self.latencies)
        return lat[min(len(lat) - 1, int(q * len(lat)))] if lat else float("nan")


class RecorderFlow:
    """Lockstep flow control against the recorders' progress (/rig/recorder_status): the slowest governs."""

    def __init__(self, window: int) -> None:
        self.window = window
        self.recorded = -1  # the last sample every recorder has
        self.ready = False  # a recorder confirmed every recorded topic is matched
        self.paused = False
        self._by: dict[str, int] = {}

    def status(self, source: str, last_sample: int) -> None:
        self.ready = True
        self._by[source] = max(self._by.get(source, -1), last_sample)
        self.recorded = min(self._by.values())

    def pause(self, k: int) -> bool:
        """Whether sample k must wait for the recorders (then paused until ``resume``)."""
        if self.window and k - self.recorded > self.window:
            self.paused = True
        return self.paused

    def resume(self, k: int) -> bool:
        """Whether a paused bench may send sample k now."""
        if self.paused and k - self.recorded <= self.window // 2:
            self.paused = False
            return True
        return False


class Watch(StrEnum):
    """What the lockstep watchdog decides for a sample without its command."""

    WAIT = "wait"
    RESEND = "resend"
    VALVE_NULL = "valve_null"  # two resends unanswered: this step runs on valve null
    END = "end"  # a controller left the graph: valve null and the run ends


def lockstep_watch(waited: float, timeout: float, resends: int, controllers_gone: bool) -> Watch:
    """The watchdog's decision after ``waited`` s without the command and ``resends`` resends of this sample."""
    if waited <= timeout:
        return Watch.WAIT
    if controllers_gone:
        return Watch.END
    return Watch.VALVE_NULL if resends >= 2 else Watch.RESEND


class RealtimeTicks:
    """The realtime tick's choice of voltage: this sample's command, else the held one, else valve null."""

    def __init__(self, period: float, stale_periods: int, stats: PacingStats) -> None:
        self.period = period
        self.stale_periods = stale_periods
        self.stats = stats
        self._stale = 0

    def voltage(self, late: float, k: int, latest: tuple[int, float] | None, held: float) -> float:
        """The voltage for sample k, the tick ``late`` s behind its schedule, ``latest`` the newest command."""
        if late > self.period:
            self.stats.overruns += 1
        if latest is not None and latest[0] == k:
            self._stale = 0
            return latest[1]
        self.stats.misses += 1
        self._stale += 1
        return held if self._stale < self.stale_periods else 0.0


class WallClockBench:
    """Realtime pacing: the bench (the simulated hardware) on the wall clock, as a rig's plant is. A valve command
    acts from the moment it comes, whichever sample it answers; a tick publishes the newest due sample, having
    integrated every period since the last one (their samples are skipped, and counted)."""

    def __init__(self, hw: SimulatedHardware, steps: int, ticks: RealtimeTicks, stats: PacingStats) -> None:
        self.hw, self.period, self.steps, self.ticks, self.stats = hw, hw.period, steps, ticks, stats
        self.latest: tuple[int, float] | None = None  # the newest command: (the sample it answers, V)
        self.held = 0.0

    def command(self, now: float, k: int, voltage: float) -> None:
        """The command answering sample ``k`` came at ``now`` (s since the start): the valve takes it (NaN: null),
        unless it answers an older sample than the command in force (out of order: a valve driver never goes back)."""
        if self.latest is not None and k < self.latest[0]:
            self.stats.stale_commands += 1
            return
        self.latest = (k, voltage)
        self.hw.write(now, voltage if math.isfinite(voltage) else 0.0)

    def null(self, now: float) -> None:
        """Valve null from ``now`` (a safety stop)."""
        self.held = 0.0
        self.hw.write(now, 0.0)

    def due(self, now: float, k: int) -> int | None:
        """The sample due at ``now`` with sample ``k`` the last published (None: not yet; ``steps``: the end). Once
        the controller has answered, a sample whose command had not come counts as a miss, and a command stale for
        ``stale_periods`` ticks nulls the valve."""
        due = min(self.steps, int(now / self.period + 1e-6))
        if due <= k:
            return None  # the timer ran early
        if self.latest is not None:  # before the controller's first command the valve is null and nothing is missed
            voltage = self.ticks.voltage(now - (k + 1) * self.period, k, self.latest, self.held)
            if voltage != self.held and voltage == 0.0:
                self.hw.write(now, 0.0)
            self.held = voltage
        self.stats.skipped += max(0, min(due, self.steps - 1) - k - 1)
        return due

    def read(self, due: int) -> HardwareSample:
        """The plant integrated up to sample ``due`` with the commands as they came; that sample."""
        return self.hw.read(due * self.period)

    def end(self) -> None:
        """The plant up to the run's end with what was written, then valve null."""
        self.hw.deactivate(self.steps * self.period)
