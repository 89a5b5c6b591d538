"""Cycles from the measured force: streaming reversal detection with hysteresis, rainflow counting (ASTM E1049,
with the ``rainflow`` library), range–mean histograms and Palmgren–Miner damage against a Basquin S–N curve.
The primitives live in core.fatigue (the test procedures count with them too); this module adds the record's noise,
the histograms and the summary ``analyze`` reports."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..fatigue import (
    BasquinCurve,
    Cycle,
    Reversal,
    ReversalDetector,
    cycle_count,
    detect_reversals,
    miner_damage,
    rainflow_cycles,
)

__all__ = ["BasquinCurve", "Cycle", "RangeMeanHistogram", "Reversal", "ReversalDetector", "cycle_count",
           "detect_reversals", "fatigue_summary", "measured_noise", "miner_damage", "noise_from_differences",
           "rainflow_cycles", "range_mean_histogram"]


def noise_from_differences(force: np.ndarray) -> float:
    """The white-noise standard deviation of a record from its sample-to-sample differences (median absolute
    deviation, so the signal's slope and a few steps do not count): sigma = 1.4826 MAD(diff F) / sqrt(2)."""
    d = np.diff(force[np.isfinite(force)])
    if d.size < 2:
        return math.nan
    return float(1.4826 * np.median(np.abs(d - np.median(d))) / math.sqrt(2.0))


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
