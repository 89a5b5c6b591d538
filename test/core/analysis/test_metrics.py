"""Metrics on synthetic responses whose numbers are known by construction."""

import numpy as np
import pytest

from hydraulic_loading.core.analysis.metrics import LoadEvent, band_rms, event_metrics, sine_metrics


def _response(t, t0=0.0):
    # first-order rise to 1000 with tau = 0.1 s, plus a 30 N bump at t0 + 1 s decaying in 0.05 s
    tau = t - t0
    f = np.where(tau >= 0, 1000 * (1 - np.exp(-tau / 0.1)), 0.0)
    f += np.where(tau >= 1.0, 30 * np.exp(-(tau - 1.0) / 0.05), 0.0)
    return f


def test_step_metrics_of_a_first_order_rise():
    t = np.arange(0, 5, 1e-4)
    f = _response(t)
    m = event_metrics(t, f, np.full_like(t, 1000.0), LoadEvent("approach", 0.0, 0.0, 1000.0), 5.0)
    assert m.rise_time_s == pytest.approx(0.1 * np.log(9), abs=2e-4)  # 10 -> 90 % of a first-order lag
    assert m.overshoot_pct == pytest.approx(3.0, abs=0.01)
    # leaves the 2 % band (20 N) at the bump and re-enters when 30 e^{-s/0.05} = 20
    assert m.settling_time_s == pytest.approx(1.0 + 0.05 * np.log(30 / 20), abs=2e-4)
    assert m.steady_state_error_n == pytest.approx(0.0, abs=1e-6)


def test_downward_step_and_unsettled_response():
    t = np.arange(0, 1, 1e-3)
    f = 1500 - 500 * (1 - np.exp(-t / 0.05))
    m = event_metrics(t, f, np.full_like(t, 1000.0), LoadEvent("step", 0.0, 1500.0, 1000.0), 1.0)
    assert m.overshoot_pct == 0.0
    assert m.rise_time_s == pytest.approx(0.05 * np.log(9), abs=2e-3)
    f2 = 1000 + 100 * np.sin(20 * t)
    m2 = event_metrics(t, f2, np.full_like(t, 1000.0), LoadEvent("step", 0.0, 1500.0, 1000.0), 1.0)
    assert m2.settling_time_s is None  # never stays in the band


def test_sine_metrics():
    t = np.arange(0, 10, 1e-3)
    ref = 1000 + 500 * np.sin(2 * np.pi * t)
    force = ref - 2 * np.sin(2 * np.pi * t)
    m = sine_metrics(t, force, ref, 5.0)
    assert m["max_error_n"] == pytest.approx(2.0, abs=1e-3)
    assert m["mean_error_n"] == pytest.approx(4 / np.pi, abs=1e-2)
    assert m["std_error_n"] == pytest.approx(np.sqrt(2), abs=1e-2)


def test_band_rms_splits_the_variance_by_frequency():
    """A 3 Hz sine of amplitude 2 plus a 40 Hz one of amplitude 1 (whole periods): A / sqrt(2) in each one's band,
    nothing between, and the bands covering 0 to Nyquist add up to the variance (Parseval)."""
    dt = 1e-3
    t = np.arange(0.0, 2.0, dt)
    x = 5.0 + 2.0 * np.sin(2 * np.pi * 3.0 * t) + np.sin(2 * np.pi * 40.0 * t)
    low, mid, high = band_rms(x, dt, [(0.0, 10.0), (10.0, 30.0), (30.0, 500.0)])
    assert low == pytest.approx(2.0 / np.sqrt(2.0), rel=1e-9) and mid == pytest.approx(0.0, abs=1e-9)
    assert high == pytest.approx(1.0 / np.sqrt(2.0), rel=1e-9)
    assert low**2 + mid**2 + high**2 == pytest.approx(np.var(x), rel=1e-9)
