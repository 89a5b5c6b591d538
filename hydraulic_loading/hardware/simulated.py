"""``simulated``: the bench (plant, servo valve, sensors, injected faults) behind the hardware interface.

The bench samples at its own clock, t_k = k T_s, as a rig's DAQ does. ``read(t)`` first integrates the plant up to
the newest sample time k = floor(t / T_s) with the voltages written so far, each from the moment it was written
(a command written late acts late; one not written at all leaves the previous one held), taking every sample on
the way as the DAQ would; it then returns sample k. In lockstep (t = k T_s exactly, each write at the time of its
read) this is the offline loop step for step.
"""

from __future__ import annotations

import math
from collections import deque
from typing import TYPE_CHECKING

from ..core.stages import BenchStage
from .interface import HardwareError, HardwareSample

if TYPE_CHECKING:
    from ..core.config import RigConfig

# a read this close below a sample time counts as at it (clock rounding, not a missed sample)
_EPS = 1e-6


class SimulatedHardware:
    """The bench as a SystemInterface; ``bench`` exposes the stage (plant, faults) to tests and the runner."""

    def __init__(self) -> None:
        self.bench: BenchStage | None = None
        self.period = 0.0
        self._held = 0.0  # the voltage in force at the start of the next period to integrate
        self._writes: deque[tuple[float, float]] = deque()
        self._last: HardwareSample | None = None
        self.active = False

    @classmethod
    def around(cls, bench: BenchStage) -> SimulatedHardware:
        """The hardware interface on an existing bench (the bench_simulator node's, in realtime pacing), active."""
        hw = cls()
        hw.bench, hw.period, hw.active = bench, bench.period, True
        return hw

    def configure(self, config: RigConfig) -> None:
        self.period = config.run.control_period
        self.bench = BenchStage(config.plant, config.sensors, config.valve, config.fault, self.period)

    def activate(self, t: float) -> None:
        if self.bench is None:
            raise HardwareError("simulated hardware: activate() before configure()")
        self.active = True

    def read(self, t: float) -> HardwareSample:
        bench = self._bench()
        due = max(bench.k, math.floor(t / self.period + _EPS))
        if self._last is not None and due == bench.k:
            self._last.periods = 0  # read again before the next sample: the same sample
            return self._last
        periods = due - bench.k if self._last is not None else 1
        while bench.k < due:
            self._advance()
            if bench.k < due:
                bench.sample()  # the DAQ's sample that nobody read
        r = bench.sample()
        self._last = HardwareSample(r.sample, r.truth, r.raw, periods)
        return self._last

    def write(self, t: float, voltage: float) -> None:
        if not self.active:
            raise HardwareError("simulated hardware: write() while not active")
        self._writes.append((t, voltage))

    def deactivate(self, t: float) -> None:
        if self.active and self.bench is not None:
            due = math.floor(t / self.period + _EPS)
            while self.bench.k < due:  # the plant up to now with what was written
                self._advance()
        self._writes.clear()
        self._held = 0.0  # valve null
        self.active = False

    def _bench(self) -> BenchStage:
        if self.bench is None or not self.active:
            raise HardwareError("simulated hardware: read() while not active")
        return self.bench

    def _advance(self) -> None:
        bench = self._bench()
        start = bench.k * self.period
        end = start + self.period
        writes = self._writes
        while writes and writes[0][0] <= start:
            self._held = writes.popleft()[1]
        changes = [(0.0, self._held)]
        while writes and writes[0][0] < end:
            tw, u = writes.popleft()
            changes.append((tw - start, u))
            self._held = u
        bench.advance_piecewise(changes)
