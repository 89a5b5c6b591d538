"""Block programmes: ramp / dwell / sine segments with repeat counts, the whole programme repeated."""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

from .base import LoadSpectrum


@dataclass(frozen=True)
class Segment:
    kind: str  # ramp | dwell | sine
    duration: float
    level: float
    amplitude: float = 0.0
    frequency: float = 1.0


class BlockProgram(LoadSpectrum):
    """A sequence of segments, each repeated, the whole program repeated; starts from ``initial``."""

    def __init__(self, segments: list[tuple[Segment, int]], program_repeats: int = 1, initial: float = 0.0) -> None:
        self._starts: list[float] = []
        self._items: list[tuple[Segment, float]] = []  # (segment, level at its start)
        t, level, cyc = 0.0, initial, 0.0
        self._cycle_at_start: list[float] = []
        for _ in range(program_repeats):
            for seg, reps in segments:
                for _ in range(reps):
                    self._starts.append(t)
                    self._items.append((seg, level))
                    self._cycle_at_start.append(cyc)
                    t += seg.duration
                    if seg.kind == "sine":
                        cyc += math.floor(seg.frequency * seg.duration)
                    level = seg.level
        self.total_duration = t
        self._end_level = level
        self._end_cycles = cyc

    def bounds(self, duration: float) -> tuple[float, float]:
        levels = [self._items[0][1]]
        for seg, _ in self._items:
            amp = abs(seg.amplitude) if seg.kind == "sine" else 0.0
            levels += [seg.level - amp, seg.level + amp]
        return min(levels), max(levels)

    def value(self, t: float) -> float:
        i = bisect.bisect_right(self._starts, t) - 1
        if i < 0:
            return self._items[0][1]
        if t >= self.total_duration:
            return self._end_level
        seg, start_level = self._items[i]
        tau = t - self._starts[i]
        if seg.kind == "ramp":
            return start_level + (seg.level - start_level) * tau / seg.duration
        if seg.kind == "sine":
            return seg.level + seg.amplitude * math.sin(2.0 * math.pi * seg.frequency * tau)
        return seg.level

    def derivatives(self, t: float) -> tuple[float, float, float, float]:
        i = bisect.bisect_right(self._starts, t) - 1
        if i < 0 or t >= self.total_duration:
            return self.value(t), 0.0, 0.0, 0.0
        seg, start_level = self._items[i]
        tau = t - self._starts[i]
        if seg.kind == "ramp":
            return self.value(t), (seg.level - start_level) / seg.duration, 0.0, 0.0
        if seg.kind == "sine":
            w = 2.0 * math.pi * seg.frequency
            sn, cs = math.sin(w * tau), math.cos(w * tau)
            a = seg.amplitude
            return seg.level + a * sn, a * w * cs, -a * w * w * sn, -a * w**3 * cs
        return seg.level, 0.0, 0.0, 0.0

    def cyclic(self, t: float) -> tuple[float, float, float] | None:
        i = bisect.bisect_right(self._starts, t) - 1
        if i < 0 or t >= self.total_duration:
            return None
        seg = self._items[i][0]
        if seg.kind != "sine" or seg.amplitude == 0.0 or seg.frequency <= 0.0:
            return None
        w = 2.0 * math.pi * seg.frequency
        return w, w * (t - self._starts[i]), seg.amplitude

    def cycles(self, t: float) -> float:
        if t >= self.total_duration:
            return self._end_cycles
        i = bisect.bisect_right(self._starts, t) - 1
        if i < 0:
            return 0.0
        seg, _ = self._items[i]
        extra = math.floor(seg.frequency * (t - self._starts[i])) if seg.kind == "sine" else 0
        return self._cycle_at_start[i] + extra

    def event_times(self, duration: float) -> list[float]:
        out = []
        for start, (seg, level) in zip(self._starts, self._items, strict=False):
            if seg.kind == "dwell" and seg.level != level and 0 < start < duration:
                out.append(start)
        return out
