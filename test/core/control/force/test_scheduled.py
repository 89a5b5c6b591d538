"""The scheduled law's bandwidth schedule (core/control/force/scheduled.py)."""

from __future__ import annotations

import pytest

from hydraulic_loading.core.control.force.scheduled import scheduled_bandwidths, settle_band
from hydraulic_loading.core.params import OuterParams


def test_the_impedance_falls_with_the_noise_scale_and_the_integral_with_its_square():
    p = OuterParams()
    w0, i0 = scheduled_bandwidths(p, 1.0)
    assert w0 == p.scheduled.bandwidth and i0 == min(p.scheduled.integral_bandwidth, w0)
    w, i = scheduled_bandwidths(p, 0.5)
    assert w == pytest.approx(0.5 * w0)
    assert i == pytest.approx(min(0.25 * p.scheduled.integral_bandwidth, w))


def test_the_integral_never_runs_above_the_impedance_it_corrects():
    p = OuterParams()
    for scale in (1.0, 0.8, 0.3, 0.05):
        w, i = scheduled_bandwidths(p, scale)
        assert i <= w


def test_the_settle_band_is_the_hold_band_or_four_sigma():
    p = OuterParams()
    assert settle_band(p, 0.0) == p.hold.band
    assert settle_band(p, 10.0 * p.hold.band) == pytest.approx(40.0 * p.hold.band)
