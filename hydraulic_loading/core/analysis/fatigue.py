"""Cycles from the measured force: streaming reversal detection with hysteresis, rainflow counting (ASTM E1049,
with the ``rainflow`` library), range–mean histograms and Palmgren–Miner damage against a Basquin S–N curve."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import rainflow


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


def noise_from_differences(force: np.ndarray) -> float:
    """The white-noise standard deviation of a record from its sample-to-sample differences (median absolute
    deviation, so the signal's slope and a few steps do not count): sigma = 1.4826 MAD(diff F) / sqrt(2)."""
    d = np.diff(force[np.isfinite(force)])
    if d.size < 2:
        return math.nan
    return float(1.4826 * np.median(np.abs(d - np.median(d))) / math.sqrt(2.0))


@dataclass(frozen=True)
class Cycle:
    """One rainflow cycle: force ``range`` and ``mean`` [N], ``count`` 1.0 (full) or 0.5 (half, the residue)."""

    range: float
    mean: float
    count: float


def rainflow_cycles(turning_points: list[float] | np.ndarray) -> list[Cycle]:
    """Rainflow cycles of a sequence of turning points (ASTM E1049-85 5.4.4, by ``rainflow.extract_cycles``)."""
    pts = [float(v) for v in turning_points]
    if len(pts) < 2:
        return []
    return [Cycle(float(r), float(m), float(c)) for r, m, c, _, _ in rainflow.extract_cycles(pts)]


def cycle_count(cycles: list[Cycle]) -> float:
    """Full cycles counted (half cycles count 0.5)."""
    return float(sum(c.count for c in cycles))


@dataclass(frozen=True)
class RangeMeanHistogram:
    """Cycle counts binned by range (rows) and mean (columns); edges in N."""

    range_edges: np.ndarray
    mean_edges: np.ndarray
    counts: np.ndarray


def range_mean_histogram(cycles: list[Cycle], range_bins: int = 16, mean_bins: int = 16) -> RangeMeanHistogram:
    """The range–mean matrix of ``cycles`` (weights are the counts, so half cycles count half)."""
    if not cycles:
        return RangeMeanHistogram(np.zeros(1), np.zeros(1), np.zeros((0, 0)))
    r = np.array([c.range for c in cycles])
    m = np.array([c.mean for c in cycles])
    w = np.array([c.count for c in cycles])
    r_hi = float(r.max()) if r.max() > 0 else 1.0
    m_lo, m_hi = float(m.min()), float(m.max())
    if m_hi - m_lo < 1e-9 * max(1.0, abs(m_hi)):
        m_lo, m_hi = m_lo - 0.5, m_hi + 0.5
    counts, re, me = np.histogram2d(r, m, bins=(range_bins, mean_bins), range=((0.0, r_hi), (m_lo, m_hi)), weights=w)
    return RangeMeanHistogram(re, me, counts)


@dataclass(frozen=True)
class BasquinCurve:
    """Basquin's S–N curve in force terms: F_a = F_f' (2 N_f)^b, F_a the force amplitude [N], F_f' the fatigue
    strength coefficient [N] (``strength_coefficient``), b < 0 the fatigue strength exponent (``exponent``)."""

    strength_coefficient: float
    exponent: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.strength_coefficient) and self.strength_coefficient > 0.0):
            raise ValueError(f"the S-N curve's strength coefficient must be a positive force in N "
                             f"(got {self.strength_coefficient!r})")
        if not (math.isfinite(self.exponent) and self.exponent < 0.0):
            raise ValueError(f"the S-N curve's exponent b must be negative (e.g. -0.1; got {self.exponent!r})")

    def cycles_to_failure(self, amplitude: float) -> float:
        """N_f = (F_a / F_f')^(1/b) / 2; infinite for a zero amplitude."""
        if amplitude <= 0.0:
            return math.inf
        return 0.5 * (amplitude / self.strength_coefficient) ** (1.0 / self.exponent)

    @classmethod
    def parse(cls, text: str) -> BasquinCurve:
        """``"F_f,b"``, e.g. ``"20000,-0.1"``."""
        parts = text.split(",")
        try:
            if len(parts) != 2:
                raise ValueError
            coefficient, exponent = float(parts[0]), float(parts[1])
        except ValueError:
            raise ValueError(f"an S-N curve is 'F_f,b' (strength coefficient in N, exponent), e.g. '20000,-0.1' "
                             f"(got {text!r})") from None
        return cls(coefficient, exponent)


def miner_damage(cycles: list[Cycle], curve: BasquinCurve) -> float:
    """Palmgren–Miner damage D = sum n_i / N_f(F_a,i), F_a = range / 2 (no mean-stress correction)."""
    return float(sum(c.count / curve.cycles_to_failure(0.5 * c.range) for c in cycles))


DEFAULT_GATE_SIGMAS = 12.0  # reversal gate in units of the measured noise: white noise crosses it ~never in 1e9 samples


def measured_noise(force: np.ndarray, in_contact: np.ndarray | None = None, min_samples: int = 100) -> tuple[float, str]:
    """The load cell's noise [N] and where it came from: the standard deviation before first contact (the specimen
    carries no load, the reading is noise) when that holds ``min_samples``, else from the differences."""
    if in_contact is not None and in_contact.size == force.size:
        free = force[np.cumsum(in_contact > 0.5) == 0]
        free = free[np.isfinite(free)]
        if free.size >= min_samples:
            return float(np.std(free)), "before contact"
    return noise_from_differences(force), "sample differences"


def _cycles_of(time: np.ndarray, force: np.ndarray, gate: float) -> tuple[list[Reversal], list[Cycle]]:
    revs = detect_reversals(time, force, gate)
    return revs, rainflow_cycles([r.value for r in revs])


def fatigue_summary(series: dict[str, np.ndarray], programme_cycles: float | None = None,
                    curve: BasquinCurve | None = None, gate_sigmas: float = DEFAULT_GATE_SIGMAS) -> dict[str, Any]:
    """Reversals and rainflow cycles of the measured force (``series["force"]``) beside those of the programme
    (``series["force_reference"]``, same gate), the range–mean histogram and, with ``curve``, the Miner damage of
    both. ``programme_cycles`` is the programme's own cycle counter at the end, where it has one."""
    time, force = series["time"], series["force"]
    noise, source = measured_noise(force, series.get("in_contact"))
    if not (math.isfinite(noise) and noise > 0.0):
        noise, source = 1e-6 * max(1.0, float(np.nanmax(np.abs(force))) if force.size else 1.0), "floor (no noise measured)"
    gate = gate_sigmas * noise
    revs, cycles = _cycles_of(time, force, gate)
    out: dict[str, Any] = {
        "noise_n": noise, "noise_source": source, "gate_sigmas": gate_sigmas, "gate_n": gate,
        "reversals": len(revs), "cycles_applied": cycle_count(cycles),
        "largest_range_n": max((c.range for c in cycles), default=0.0),
        "programme_cycles": programme_cycles,
    }
    if "force_reference" in series:
        _, programmed = _cycles_of(time, series["force_reference"], gate)
        out["cycles_programmed"] = cycle_count(programmed)
        out["largest_programmed_range_n"] = max((c.range for c in programmed), default=0.0)
    else:
        programmed = []
    hist = range_mean_histogram(cycles)
    out["histogram"] = {"range_edges_n": hist.range_edges.tolist(), "mean_edges_n": hist.mean_edges.tolist(),
                        "counts": hist.counts.tolist()}
    top = max([c.range for c in cycles] + [c.range for c in programmed] + [0.0])
    edges = np.linspace(0.0, top if top > 0.0 else 1.0, 17)
    out["range_histogram"] = {
        "edges_n": edges.tolist(),
        "applied": np.histogram([c.range for c in cycles], edges, weights=[c.count for c in cycles])[0].tolist(),
        "programmed": np.histogram([c.range for c in programmed], edges,
                                   weights=[c.count for c in programmed])[0].tolist()}
    if curve is not None:
        out["sn_curve"] = {"strength_coefficient_n": curve.strength_coefficient, "exponent": curve.exponent}
        out["damage_applied"] = miner_damage(cycles, curve)
        if programmed:
            out["damage_programmed"] = miner_damage(programmed, curve)
    return out
