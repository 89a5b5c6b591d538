"""CSV playback of a load history: two columns, time s and force N, linearly interpolated, held after the end."""

from __future__ import annotations

import bisect
import csv
import math
from pathlib import Path

from ...params import ParameterError
from .base import LoadSpectrum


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
