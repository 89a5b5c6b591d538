"""Damping laws (core.control.force.damping): the registries, what each law tells the outer loop, the variable law's switch
and its noise-aware fix."""

import numpy as np
import pytest

from hydraulic_loading.core.control.force.controller import FORCE_LAWS
from hydraulic_loading.core.control.force.damping import DAMPING_LAWS, damping_law, rate_noise
from hydraulic_loading.core.params import OuterParams, VariableDampingParams, choices_of

DT = 2e-4


def test_the_registries_are_the_parameter_choices():
    """Every damping_mode names a force law; the paper's two have a damping law, and each law says what auto
    means for the estimator and whether the approach protection applies."""
    assert tuple(FORCE_LAWS) == choices_of(OuterParams, "damping_mode") == ("fixed", "variable", "scheduled")
    assert tuple(DAMPING_LAWS) == ("fixed", "variable")
    assert FORCE_LAWS["scheduled"].estimator == "rls" and FORCE_LAWS["fixed"].estimator == "gradient"
    assert not FORCE_LAWS["scheduled"].approach_guard and FORCE_LAWS["variable"].approach_guard


def test_variable_law_switches_on_a_fast_force_error_only():
    """(38)-(39): B_i below D_max; above it B_i + B_h exp(-F_E^2 / sigma) (full B_h at F_E = 0)."""
    p, law = OuterParams(), damping_law("variable")
    assert law.damping(p, 0.0, 0.5 * p.variable.rate_threshold, 0.0) == p.variable.initial
    assert law.damping(p, 0.0, 2.0 * p.variable.rate_threshold, 0.0) == p.variable.initial + p.variable.range
    assert law.damping(p, 0.0, 2.0 * p.variable.rate_threshold, 10 * p.variable.rate_threshold) == p.variable.initial


def test_noise_aware_fix_filters_slower_with_more_noise_and_is_off_at_zero_sigmas():
    law, p = damping_law("variable"), OuterParams()
    tau1, thr1 = law.rate_filter(p, 1.0, DT)
    tau2, thr2 = law.rate_filter(p, 2.0, DT)
    assert tau2 > tau1 >= p.error_rate_time_constant and thr1 > 0.0
    # the filter is slowed until damping_rate_sigmas of its noise fit under D_max: the threshold stays at D_max
    assert thr1 <= 1.01 * p.variable.rate_threshold and thr2 <= 1.01 * p.variable.rate_threshold
    assert law.rate_filter(OuterParams(variable=VariableDampingParams(rate_sigmas=0.0)), 1.0, DT) == (p.error_rate_time_constant, 0.0)


def test_variable_switch_noise_level_matches_a_simulation():
    """rate_noise() is the std of the filtered difference of white noise: checked by simulation."""
    rng = np.random.default_rng(6)
    n = rng.normal(0.0, 1.0, 200_000)
    tau = 1e-3
    a = DT / (tau + DT)
    y, out = 0.0, []
    for d in np.diff(n) / DT:
        y += a * (d - y)
        out.append(y)
    assert np.std(out[1000:]) == pytest.approx(rate_noise(1.0, DT, tau), rel=0.03)
