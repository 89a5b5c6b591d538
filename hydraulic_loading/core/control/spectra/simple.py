"""Constant, steps, ramp and sine programmes."""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

from .base import LoadSpectrum


@dataclass(frozen=True)
class Constant(LoadSpectrum):
    level: float

    def value(self, t: float) -> float:
        return self.level

    def bounds(self, duration: float) -> tuple[float, float]:
        return self.level, self.level


@dataclass(frozen=True)
class Steps(LoadSpectrum):
    """Level ``values[i]`` from ``times[i]`` on; before ``times[0]`` the first level."""

    times: tuple[float, ...]
    values: tuple[float, ...]

    def value(self, t: float) -> float:
        i = bisect.bisect_right(self.times, t) - 1
        return self.values[max(i, 0)]

    def event_times(self, duration: float) -> list[float]:
        return [t for t, a, b in zip(self.times[1:], self.values, self.values[1:], strict=False) if t < duration and a != b]

    def bounds(self, duration: float) -> tuple[float, float]:
        seen = [v for t, v in zip(self.times, self.values, strict=False) if t <= duration] or [self.values[0]]
        return min(seen), max(seen)


@dataclass(frozen=True)
class Ramp(LoadSpectrum):
    start: float
    rate: float
    end_time: float = math.inf

    def value(self, t: float) -> float:
        return self.start + self.rate * min(t, self.end_time)

    def bounds(self, duration: float) -> tuple[float, float]:
        ends = (self.start, self.value(duration))
        return min(ends), max(ends)

    def derivatives(self, t: float) -> tuple[float, float, float, float]:
        return self.value(t), (self.rate if t < self.end_time else 0.0), 0.0, 0.0


@dataclass(frozen=True)
class Sine(LoadSpectrum):
    """mean + amplitude sin(2 pi f t); after ``cycle_limit`` cycles (if > 0) holds the mean."""

    mean: float
    amplitude: float
    frequency: float
    cycle_limit: int = 0

    def value(self, t: float) -> float:
        if self.cycle_limit and self.frequency * t >= self.cycle_limit:
            return self.mean
        return self.mean + self.amplitude * math.sin(2.0 * math.pi * self.frequency * t)

    def bounds(self, duration: float) -> tuple[float, float]:
        return self.mean - abs(self.amplitude), self.mean + abs(self.amplitude)

    def cycles(self, t: float) -> float:
        n = math.floor(self.frequency * max(t, 0.0))
        return float(min(n, self.cycle_limit) if self.cycle_limit else n)

    def cyclic(self, t: float) -> tuple[float, float, float] | None:
        if self.amplitude == 0.0 or self.frequency <= 0.0 or (self.cycle_limit and self.frequency * t >= self.cycle_limit):
            return None
        w = 2.0 * math.pi * self.frequency
        return w, w * t, self.amplitude

    def derivatives(self, t: float) -> tuple[float, float, float, float]:
        if self.cycle_limit and self.frequency * t >= self.cycle_limit:
            return self.mean, 0.0, 0.0, 0.0
        w = 2.0 * math.pi * self.frequency
        sn, cs = math.sin(w * t), math.cos(w * t)
        a = self.amplitude
        return self.mean + a * sn, a * w * cs, -a * w * w * sn, -a * w**3 * cs
