"""Rainflow counting of a turning-point stream as it grows: the damage so far at any moment, for an end condition."""

from __future__ import annotations

from dataclasses import dataclass, field

import rainflow

from .counting import BasquinCurve, rainflow_cycles


@dataclass
class StreamingRainflow:
    """Closed rainflow cycles and their Miner damage, kept as turning points arrive (``add``).

    Each batch of ``batch`` points runs through ``rainflow.extract_cycles`` (ASTM E1049's three-point method)
    after the residue of the batches before: the library's own state, its stack of turning points no cycle has
    taken yet. The cycles it closes and the half cycles of the start points it discards are final; the residue
    counts as half cycles until more points arrive. ``cycles`` and ``damage`` equal those of ``rainflow_cycles`` /
    ``miner_damage`` over the whole stream at any moment, and the residue stays as short as the library's.
    """

    curve: BasquinCurve | None = None
    batch: int = 32
    closed_cycles: float = 0.0
    closed_damage: float = 0.0
    _residue: list[float] = field(default_factory=list)
    _pending: list[float] = field(default_factory=list)

    def add(self, turning_point: float) -> None:
        """One confirmed reversal of the force [N]."""
        self._pending.append(float(turning_point))
        if len(self._pending) >= self.batch:
            self.flush()

    def flush(self) -> None:
        """Count what has arrived."""
        points = self._residue + self._pending
        self._pending = []
        if len(points) < 3:
            self._residue = points
            return
        out = list(rainflow.extract_cycles(points))
        # the library ends by emitting what is left on its stack (the residue) as a chain of half cycles; its
        # residue has strictly decreasing ranges, and a start point it discarded earlier breaks that (its range was
        # at most the next one), so the residue is the longest strictly decreasing tail of the final chain
        tail = len(out)
        while tail > 0 and out[tail - 1][2] == 0.5 and (tail == len(out) or out[tail - 1][4] == out[tail][3]):
            tail -= 1
        chain = [int(c[3]) for c in out[tail:]] + [len(points) - 1]
        first = len(chain) - 2
        while first > 0 and abs(points[chain[first]] - points[chain[first - 1]]) > \
                abs(points[chain[first + 1]] - points[chain[first]]):
            first -= 1
        residue_start = tail + first  # outputs from here on are the residue's halves, not yet final
        curve = self.curve
        for rng, _mean, count, _start, _end in out[:residue_start]:
            self.closed_cycles += count
            if curve is not None:
                self.closed_damage += count / curve.cycles_to_failure(0.5 * rng)
        self._residue = [points[i] for i in chain[first:]]

    @property
    def residue(self) -> list[float]:
        self.flush()
        return list(self._residue)

    @property
    def cycles(self) -> float:
        """Cycles counted so far, the residue as half cycles."""
        halves = rainflow_cycles(self.residue)  # flushes first
        return self.closed_cycles + sum(c.count for c in halves)

    @property
    def damage(self) -> float:
        """Miner damage so far (0 without an S–N curve), the residue as half cycles."""
        if self.curve is None:
            return 0.0
        curve, halves = self.curve, rainflow_cycles(self.residue)  # flushes first
        return self.closed_damage + sum(c.count / curve.cycles_to_failure(0.5 * c.range) for c in halves)
