"""The bench simulator's pacing and flow control, apart from its ROS shell (no rclpy here).

    lockstep   each sample waits for its valve command; no command within ``lockstep_timeout``: the sample is
               sent again, twice, then the valve is nulled for that step; a controller that left the graph ends
               the run. With a recorder (``recorder_window`` > 0) the bench pauses while the slowest recorder
               lags more than the window and resumes once it is within half of it.
    realtime   a tick every period on the wall clock takes the newest command for this sample; without one the
               last command is held, and after ``stale_periods`` ticks the valve is nulled (the valve driver's
               safe action). A tick that comes more than a period late is counted (the rate was not held).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from enum import StrEnum


@dataclass(slots=True)
class PacingStats:
    """What the pacing counts (published on /diagnostics)."""

    misses: int = 0  # realtime: ticks without a command for their sample
    overruns: int = 0  # realtime: ticks more than a period behind their schedule
    resends: int = 0  # lockstep: samples sent again
    stale_commands: int = 0  # steps run on a stale or null command
    latencies: deque[float] = field(default_factory=lambda: deque(maxlen=5000))  # sample -> its command, s

    def values(self, pacing: str, k: int, steps: int, run_wall: float) -> list[tuple[str, str]]:
        """The /diagnostics key-values of the pacing."""
        return [(key, str(v)) for key, v in (
            ("pacing", pacing), ("step", k), ("steps_total", steps), ("deadline_misses", self.misses),
            ("overruns", self.overruns), ("resends", self.resends), ("stale_commands", self.stale_commands),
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
