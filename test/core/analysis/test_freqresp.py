"""Stepped-sine estimation (core.analysis.freqresp): phasors through noise, -3 dB bandwidth, margins of a sampled loop."""

import math

import numpy as np
import pytest

from hydraulic_loading.core.analysis.freqresp import bandwidth, log_frequencies, loop_margins, measurement_window, phasor
from hydraulic_loading.core.control.position.loop_model import margins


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
