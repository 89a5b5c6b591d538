"""Cycles from the measured force: reversals with a gate, rainflow (ASTM E1049), histograms, Miner damage."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hydraulic_loading.core.analysis.fatigue import (
    BasquinCurve,
    ReversalDetector,
    cycle_count,
    detect_reversals,
    fatigue_summary,
    measured_noise,
    miner_damage,
    rainflow_cycles,
    range_mean_histogram,
)

ASTM_E1049 = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0]


def _by_range(cycles) -> dict[float, float]:
    out: dict[float, float] = {}
    for c in cycles:
        out[c.range] = out.get(c.range, 0.0) + c.count
    return out


def test_the_astm_e1049_example_counts_as_the_standard_says():
    assert _by_range(rainflow_cycles(ASTM_E1049)) == {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}


def test_a_sampled_history_gives_the_same_reversals_and_counts():
    """The example sampled at 100 points per segment: the detector finds its nine turning points exactly."""
    t = np.linspace(0.0, 8.0, 801)
    f = np.interp(t, np.arange(9.0), ASTM_E1049)
    revs = detect_reversals(t, f, 0.5)
    assert [r.value for r in revs] == ASTM_E1049
    assert [r.kind for r in revs[:3]] == ["valley", "peak", "valley"]
    assert _by_range(rainflow_cycles([r.value for r in revs])) == {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}


def test_the_gate_drops_excursions_smaller_than_it():
    """A 2 N ripple at 40 Hz on a 100 N cycle at 1 Hz: a 5 N gate sees only the cycle; a 1 N gate sees the ripple
    too, where it reverses the force (near the peaks and valleys, where the cycle's slope is below the ripple's)."""
    t = np.linspace(0.0, 3.0, 30001)
    f = 50.0 * np.sin(2 * np.pi * t) + 1.0 * np.sin(2 * np.pi * 40.0 * t)
    assert cycle_count(rainflow_cycles([r.value for r in detect_reversals(t, f, 5.0)])) == pytest.approx(3.0, abs=0.5)
    assert len(detect_reversals(t, f, 1.0)) > 20


def test_noise_alone_makes_no_reversal_at_the_default_gate():
    """White noise of sigma 1 N, 2e5 samples: 12 sigma is never crossed back."""
    rng = np.random.default_rng(3)
    f = rng.normal(0.0, 1.0, 200_000)
    t = np.arange(f.size) * 2e-4
    noise, source = measured_noise(f)
    assert noise == pytest.approx(1.0, rel=0.05) and source == "sample differences"
    assert len(detect_reversals(t, f, 12.0 * noise)) == 0


def test_a_noisy_sine_counts_its_cycles():
    """500 N amplitude at 2 Hz for 5 s with 1 N of noise: 10 full cycles, ranges within 12 sigma of 1000 N."""
    rng = np.random.default_rng(0)
    t = np.arange(0.0, 5.0, 2e-4)
    ref = 1000.0 + 500.0 * np.sin(2 * np.pi * 2.0 * t)
    f = ref + rng.normal(0.0, 1.0, t.size)
    s = fatigue_summary({"time": t, "force": f, "force_reference": ref}, programme_cycles=10.0)
    assert s["cycles_applied"] == pytest.approx(10.0, abs=0.5)
    assert s["cycles_programmed"] == pytest.approx(s["cycles_applied"], abs=0.5)
    assert abs(s["largest_range_n"] - 1000.0) < 12.0 + 2 * 4.5  # the gate, and two noise extremes
    assert sum(map(sum, s["histogram"]["counts"])) == pytest.approx(s["cycles_applied"])
    assert sum(s["range_histogram"]["applied"]) == pytest.approx(s["cycles_applied"])


def test_the_noise_before_contact_is_the_measured_noise():
    rng = np.random.default_rng(1)
    f = np.concatenate([rng.normal(0.0, 2.0, 1000), 500.0 + rng.normal(0.0, 2.0, 1000)])
    contact = np.concatenate([np.zeros(1000), np.ones(1000)])
    noise, source = measured_noise(f, contact)
    assert source == "before contact" and noise == pytest.approx(2.0, rel=0.1)


def test_miner_damage_of_constant_amplitude_is_n_over_n_f():
    curve = BasquinCurve(20_000.0, -0.1)
    n_f = curve.cycles_to_failure(500.0)
    assert n_f == pytest.approx(0.5 * (500.0 / 20_000.0) ** -10.0)
    cycles = rainflow_cycles([0.0, 1000.0] * 50 + [0.0])  # 50 cycles of 1000 N range (the first a half)
    assert miner_damage(cycles, curve) == pytest.approx(cycle_count(cycles) / n_f)
    assert curve.cycles_to_failure(0.0) == math.inf


def test_bad_curves_and_gates_are_refused_with_a_reason():
    with pytest.raises(ValueError, match="negative"):
        BasquinCurve(20_000.0, 0.1)
    with pytest.raises(ValueError, match="'F_f,b'"):
        BasquinCurve.parse("20000")
    with pytest.raises(ValueError, match="positive"):
        ReversalDetector(0.0)
    assert BasquinCurve.parse("2e4,-0.12") == BasquinCurve(20_000.0, -0.12)


def test_non_finite_samples_are_skipped_and_an_empty_record_counts_nothing():
    det = ReversalDetector(1.0)
    assert det.step(0.0, math.nan) is None
    assert rainflow_cycles([]) == [] and range_mean_histogram([]).counts.size == 0
