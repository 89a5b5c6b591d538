"""Parameter guardrails that know the plant: each rejected set says what to change and changes nothing."""

import pytest

from hydraulic_loading.core.params import ParameterError, RigConfig


@pytest.mark.parametrize("values, field, hint", [
    ({"control_period": 4.0e-4}, "control_period", "shorten the period"),
    ({"observer.bandwidth": 2000.0, "control_period": 3.0e-4}, "control_period", "lower the bandwidth"),
    ({"estimator.initial_stiffness": 5.0e4, "estimator.stiffness_max": 3.0e4}, "estimator.initial_stiffness", "widen"),
    ({"inner.beta_1_initial": 5.0e6}, "inner.beta_1_initial", "widen the bounds"),
    ({"outer.damping_mode": "fixed", "outer.impedance_damping": 50.0}, "outer.impedance_damping", "raise it"),
    ({"outer.damping_mode": "variable", "outer.damping_initial": 10.0}, "outer.damping_initial", "raise it"),
])
def test_rejected_with_a_reason(values, field, hint):
    base = RigConfig()
    with pytest.raises(ParameterError) as info:
        base.with_values(values)
    assert info.value.name == field and hint in info.value.reason
    assert base == RigConfig()  # nothing changed


def test_a_longer_period_is_fine_with_a_lower_bandwidth():
    assert RigConfig().with_values({"observer.bandwidth": 500.0, "control_period": 4.5e-4}).run.control_period == 4.5e-4
