"""The classical loop's linear model and margins (core.control.position.loop_model)."""

import itertools
import math

import numpy as np
import pytest

from hydraulic_loading.core.control.position.loop_model import (
    ROBUST_GAIN_MARGIN_DB,
    TARGET_GAIN_MARGIN_DB,
    TARGET_PHASE_MARGIN_DEG,
    automatic_design,
    classical_margins,
    margins,
)
from hydraulic_loading.core.params import ClassicalParams, InnerParams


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
    inner = InnerParams(valve_natural_frequency=150.0, classical=ClassicalParams(pressure_feedback=0.0))
    gms = [classical_margins(inner, 2e-4, k).gain_margin_db for k in (50.0, 100.0, 200.0, 400.0)]
    assert all(b < a for a, b in itertools.pairwise(gms))
    assert gms[0] - gms[1] == pytest.approx(20 * math.log10(2.0), abs=0.3)  # a proportional loop: 6 dB per doubling


@pytest.mark.parametrize("valve, integral", [(150.0, 10.0), (100.0, 10.0), (150.0, 14.0), (100.0, 14.0)])
def test_automatic_design_meets_its_targets_and_slows_with_the_valve(valve, integral):
    """The default w_i and the valve profiles' 14 rad/s (config/valve/*.yaml)."""
    inner = InnerParams(valve_natural_frequency=valve, classical=ClassicalParams(position_integral=integral))
    kx, kp = automatic_design(inner, 2e-4)
    m = classical_margins(inner, 2e-4, kx, kp)
    assert m.gain_margin_db >= TARGET_GAIN_MARGIN_DB - 0.5  # the design grid is coarser than this check's
    assert m.phase_margin_deg >= TARGET_PHASE_MARGIN_DEG - 1.0
    assert ROBUST_GAIN_MARGIN_DB > 0 and kp >= 0.0
    faster = automatic_design(InnerParams(valve_natural_frequency=2 * valve,
                                          classical=ClassicalParams(position_integral=integral)), 2e-4)[0]
    assert faster > kx
