"""The classical loop's linear model and margins (core.loop_model) and the stepped-sine estimator (core.freqresp)."""

import itertools
import math

import numpy as np
import pytest

from hydraulic_loading.core.freqresp import bandwidth, log_frequencies, loop_margins, measurement_window, phasor
from hydraulic_loading.core.loop_model import (
    ROBUST_GAIN_MARGIN_DB,
    TARGET_GAIN_MARGIN_DB,
    TARGET_PHASE_MARGIN_DEG,
    automatic_design,
    classical_margins,
    margins,
)
from hydraulic_loading.core.params import InnerParams


def test_margins_of_a_textbook_loop():
    """L = K / (s (s + 1)^2): phase crossover at 1 rad/s where |L| = K / 2, so GM = 20 log10(2 / K)."""
    w = np.logspace(-3, 3, 20000)
    s = 1j * w
    m = margins(w, 0.5 / (s * (s + 1) ** 2))
    assert m.gain_margin_db == pytest.approx(20 * math.log10(4.0), abs=0.05)
    assert m.phase_crossover_rad_s == pytest.approx(1.0, rel=0.01)
    # phase margin: |L(jw_c)| = 1 -> w_c (w_c^2 + 1) = 0.5; PM = 180 - 90 - 2 atan(w_c)
    wc = 0.4239  # root of w^3 + w - 0.5
    assert m.phase_margin_deg == pytest.approx(90 - 2 * math.degrees(math.atan(wc)), abs=0.2)


def test_margins_fall_as_the_position_gain_rises():
    inner = InnerParams(valve_natural_frequency=150.0, pressure_feedback=0.0)
    gms = [classical_margins(inner, 2e-4, k).gain_margin_db for k in (50.0, 100.0, 200.0, 400.0)]
    assert all(b < a for a, b in itertools.pairwise(gms))
    assert gms[0] - gms[1] == pytest.approx(20 * math.log10(2.0), abs=0.3)  # a proportional loop: 6 dB per doubling


@pytest.mark.parametrize("valve", [150.0, 100.0])
def test_automatic_design_meets_its_targets_and_slows_with_the_valve(valve):
    inner = InnerParams(valve_natural_frequency=valve)
    kx, kp = automatic_design(inner, 2e-4)
    m = classical_margins(inner, 2e-4, kx, kp)
    assert m.gain_margin_db >= TARGET_GAIN_MARGIN_DB - 0.5  # the design grid is coarser than this check's
    assert m.phase_margin_deg >= TARGET_PHASE_MARGIN_DEG - 1.0
    assert ROBUST_GAIN_MARGIN_DB > 0 and kp >= 0.0
    faster = automatic_design(InnerParams(valve_natural_frequency=2 * valve), 2e-4)[0]
    assert faster > kx


def test_phasor_recovers_amplitude_and_phase_through_noise():
    rng = np.random.default_rng(1)
    f = 7.0
    settle, measure = measurement_window(f)
    t = np.arange(0.0, measure, 2e-4)
    x = 3.0 + 0.5 * np.cos(2 * math.pi * f * t + 0.3) + rng.normal(0.0, 0.2, t.size)
    p = phasor(x, t, f)
    sigma = 0.2 / (0.5 * math.sqrt(t.size / 2))  # relative std of the estimate: noise / (A sqrt(N / 2)) = 0.012
    assert abs(p) == pytest.approx(0.5, rel=5 * sigma)
    assert math.atan2(p.imag, p.real) == pytest.approx(0.3, abs=5 * sigma)
    assert settle >= 2 / f and measure * f == pytest.approx(round(measure * f))


def test_bandwidth_and_margins_of_sampled_responses():
    """A first-order lag's -3 dB point is its corner; margins of a sampled L match the analytic ones."""
    f = log_frequencies(1.0, 1000.0, 40)
    corner = 37.0
    mag = [1.0 / math.sqrt(1 + (x / corner) ** 2) for x in f]
    assert bandwidth(f, mag) == pytest.approx(corner, rel=0.02)
    s = [2j * math.pi * x for x in f]
    loop = [800.0 / (z * (1 + z / 400.0) * (1 + z / 2000.0)) for z in s]
    w = np.logspace(math.log10(2 * math.pi), math.log10(2 * math.pi * 1000), 20000)
    z = 1j * w
    exact = margins(w, 800.0 / (z * (1 + z / 400.0) * (1 + z / 2000.0)))
    m = loop_margins(f, loop)
    assert m.gain_margin_db == pytest.approx(exact.gain_margin_db, abs=0.3)
    assert m.phase_margin_deg == pytest.approx(exact.phase_margin_deg, abs=1.0)
