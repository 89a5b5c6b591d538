"""Load spectra F_r(t): each is a function of time that also counts its completed cycles.

Kinds: constant, steps, ramp, sine (mean, amplitude, frequency, optional cycle count), block
program (ramp / dwell / sine segments with repeat counts, the whole program repeated), and CSV
playback (two columns: time s, force N; linear interpolation, held after the end).
"""

from __future__ import annotations

import bisect
import csv
import math
from dataclasses import dataclass
from pathlib import Path

from ..params import ParameterError, SpectrumParams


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


class CsvPlayback(LoadSpectrum):
    """Linear interpolation of (time, force) rows; holds the first/last value outside."""

    def __init__(self, times: list[float], forces: list[float]) -> None:
        self.times, self.forces = times, forces

    @classmethod
    def from_file(cls, path: str | Path) -> CsvPlayback:
        """Read and validate a two-column CSV (a header row is allowed)."""
        path = Path(path)
        if not path.is_file():
            raise ParameterError("spectrum.csv_path", f"no such file '{path}'")
        times: list[float] = []
        forces: list[float] = []
        with path.open(newline="") as fh:
            for lineno, row in enumerate(csv.reader(fh), start=1):
                if not row or row[0].strip().startswith("#"):
                    continue
                try:
                    t, f = float(row[0]), float(row[1])
                except (ValueError, IndexError):
                    if lineno == 1 and not times:
                        continue  # header
                    raise ParameterError("spectrum.csv_path", f"{path}:{lineno}: expected 'time,force', got {row!r}") from None
                if not (math.isfinite(t) and math.isfinite(f)):
                    raise ParameterError("spectrum.csv_path", f"{path}:{lineno}: non-finite value")
                if times and t <= times[-1]:
                    raise ParameterError("spectrum.csv_path", f"{path}:{lineno}: time {t} does not increase")
                times.append(t)
                forces.append(f)
        if len(times) < 2:
            raise ParameterError("spectrum.csv_path", f"{path}: needs at least two rows")
        return cls(times, forces)

    def bounds(self, duration: float) -> tuple[float, float]:
        return min(self.forces), max(self.forces)

    def value(self, t: float) -> float:
        ts = self.times
        if t <= ts[0]:
            return self.forces[0]
        if t >= ts[-1]:
            return self.forces[-1]
        i = bisect.bisect_right(ts, t) - 1
        a = (t - ts[i]) / (ts[i + 1] - ts[i])
        return self.forces[i] + a * (self.forces[i + 1] - self.forces[i])

    def derivatives(self, t: float) -> tuple[float, float, float, float]:
        ts = self.times
        if t <= ts[0] or t >= ts[-1]:
            return self.value(t), 0.0, 0.0, 0.0
        i = bisect.bisect_right(ts, t) - 1
        return self.value(t), (self.forces[i + 1] - self.forces[i]) / (ts[i + 1] - ts[i]), 0.0, 0.0


def build_spectrum(p: SpectrumParams, base_dir: Path | None = None) -> LoadSpectrum:
    """The spectrum a ``SpectrumParams`` describes (``Delayed`` by its ``start_time`` when that is > 0)."""
    programme = _build_programme(p, base_dir)
    return Delayed(programme, p.start_time) if p.start_time > 0.0 else programme


def _build_programme(p: SpectrumParams, base_dir: Path | None) -> LoadSpectrum:
    if p.kind == "constant":
        return Constant(p.level)
    if p.kind == "steps":
        return Steps(tuple(float(t) for t in p.step_times), tuple(float(v) for v in p.step_values))
    if p.kind == "ramp":
        return Ramp(p.level, p.ramp_rate, p.ramp_end)
    if p.kind == "sine":
        return Sine(p.level, p.amplitude, p.frequency, p.cycles)
    if p.kind == "block":
        segs = [
            (Segment(k, float(d), float(lv), float(a), float(f)), int(r))
            for k, d, lv, a, f, r in zip(
                p.segment_kinds, p.segment_durations, p.segment_levels,
                p.segment_amplitudes, p.segment_frequencies, p.segment_repeats, strict=False,
            )
        ]
        return BlockProgram(segs, p.program_repeats, initial=p.level)
    if p.kind == "csv":
        path = Path(p.csv_path)
        if not path.is_absolute() and base_dir is not None:
            path = base_dir / path
        return CsvPlayback.from_file(path)
    raise ParameterError("spectrum.kind", f"unknown kind '{p.kind}'")
