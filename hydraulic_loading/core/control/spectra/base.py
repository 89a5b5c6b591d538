"""The load-spectrum interface, and a programme delayed by a pre-test zero."""

from __future__ import annotations

from dataclasses import dataclass


class LoadSpectrum:
    """Base: ``value(t)`` in N and ``cycles(t)``, the number of completed load cycles."""

    def value(self, t: float) -> float:
        raise NotImplementedError

    def cycles(self, t: float) -> float:
        return 0.0

    def derivatives(self, t: float) -> tuple[float, float, float, float]:
        """F_r and its first three time derivatives at t: what a rig that knows its programme can feed forward.
        Steps have no derivative here (they are shaped by the command filter)."""
        return self.value(t), 0.0, 0.0, 0.0

    def event_times(self, duration: float) -> list[float]:
        """Times of discontinuities (steps) up to ``duration``, for the metrics."""
        return []

    def bounds(self, duration: float) -> tuple[float, float]:
        """The lowest and highest F_r over [0, ``duration``] (N): the test's envelope is checked against it."""
        raise NotImplementedError

    def cyclic(self, t: float) -> tuple[float, float, float] | None:
        """(omega rad/s, phase rad, amplitude N) while F_r is a sine at t, else None: what a cyclic
        compensator (core.control.force.harmonic) locks to. The phase is that of the programme's own sin()."""
        return None

    @property
    def start_time(self) -> float:
        """Bench time at which the programme starts (before it: a pre-test zero, F_r = 0)."""
        return 0.0

    @property
    def finished(self) -> bool:
        """The programme has ended and the run with it (a procedure's end; a spectrum runs to run.duration)."""
        return False

    @property
    def stateful(self) -> bool:
        """F_r depends on what happened (a procedure), not on time alone: there are no load events to judge."""
        return False


@dataclass(frozen=True)
class Delayed(LoadSpectrum):
    """A programme that starts at ``start`` s of bench time (``spectrum.start_time``): F_r = 0 before, while the
    rig holds and zeroes its load cell; the programme's own times count from ``start``."""

    programme: LoadSpectrum
    start: float

    @property
    def start_time(self) -> float:
        return self.start

    def value(self, t: float) -> float:
        return 0.0 if t < self.start else self.programme.value(t - self.start)

    def derivatives(self, t: float) -> tuple[float, float, float, float]:
        return (0.0, 0.0, 0.0, 0.0) if t < self.start else self.programme.derivatives(t - self.start)

    def cycles(self, t: float) -> float:
        return 0.0 if t < self.start else self.programme.cycles(t - self.start)

    def event_times(self, duration: float) -> list[float]:
        return [self.start + e for e in self.programme.event_times(duration - self.start)]

    def cyclic(self, t: float) -> tuple[float, float, float] | None:
        return None if t < self.start else self.programme.cyclic(t - self.start)

    def bounds(self, duration: float) -> tuple[float, float]:
        lo, hi = self.programme.bounds(max(0.0, duration - self.start))
        return min(lo, 0.0), max(hi, 0.0)
