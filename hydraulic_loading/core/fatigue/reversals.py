"""Streaming reversal (peak / valley) detection with hysteresis: the turning points cycles are counted from."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Reversal:
    """A confirmed turning point of the force: a ``peak`` or a ``valley`` at ``time`` [s] with ``value`` [N]."""

    time: float
    value: float
    kind: str


@dataclass
class ReversalDetector:
    """Peak/valley detection with hysteresis (a "gate"), one sample per ``step``.

    The running extreme becomes a reversal once the signal has come back from it by more than ``hysteresis`` [N], so
    excursions smaller than the gate (noise) make none. A reversal is reported when it is confirmed, i.e. late by the
    time the signal takes to travel the gate back.
    """

    hysteresis: float
    _direction: int = 0  # +1 rising (tracking a peak), -1 falling (tracking a valley), 0 not yet known
    _extreme: float = math.nan
    _extreme_time: float = math.nan
    _low: float = math.nan
    _low_time: float = math.nan
    _high: float = math.nan
    _high_time: float = math.nan
    _first: bool = field(default=True, repr=False)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.hysteresis) and self.hysteresis > 0.0):
            raise ValueError(f"hysteresis must be a positive finite force in N (got {self.hysteresis!r})")

    def step(self, time: float, value: float) -> Reversal | None:
        """Feed one sample; returns the reversal it confirms, if any. Non-finite samples are skipped."""
        if not math.isfinite(value):
            return None
        if self._first:
            self._first = False
            self._low = self._high = value
            self._low_time = self._high_time = time
            return None
        if self._direction == 0:  # until the first swing larger than the gate, watch both extremes
            if value > self._high:
                self._high, self._high_time = value, time
            if value < self._low:
                self._low, self._low_time = value, time
            if value - self._low > self.hysteresis:
                self._direction, self._extreme, self._extreme_time = 1, value, time
                return Reversal(self._low_time, self._low, "valley")
            if self._high - value > self.hysteresis:
                self._direction, self._extreme, self._extreme_time = -1, value, time
                return Reversal(self._high_time, self._high, "peak")
            return None
        if self._direction * (value - self._extreme) > 0.0:
            self._extreme, self._extreme_time = value, time
            return None
        if self._direction * (self._extreme - value) > self.hysteresis:
            rev = Reversal(self._extreme_time, self._extreme, "peak" if self._direction > 0 else "valley")
            self._direction = -self._direction
            self._extreme, self._extreme_time = value, time
            return rev
        return None

    def pending(self) -> Reversal | None:
        """The running extreme not yet confirmed (the end of a record counts it as a last half cycle's end)."""
        if self._direction == 0:
            return None
        return Reversal(self._extreme_time, self._extreme, "peak" if self._direction > 0 else "valley")


def detect_reversals(time: np.ndarray, force: np.ndarray, hysteresis: float) -> list[Reversal]:
    """Every reversal of a record, the last unconfirmed extreme included."""
    det = ReversalDetector(hysteresis)
    out = [r for t, f in zip(time.tolist(), force.tolist(), strict=True) if (r := det.step(t, f)) is not None]
    last = det.pending()
    if last is not None:
        out.append(last)
    return out
