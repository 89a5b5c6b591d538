"""Parameter guardrails that know the plant: each rejected set says what to change and changes nothing."""

import pytest

from hydraulic_loading.core.config import RigConfig
from hydraulic_loading.core.params import ParameterError


@pytest.mark.parametrize("values, field, hint", [
    ({"control_period": 6.0e-4}, "control_period", "shorten the period"),
    ({"observer.bandwidth": 4000.0, "control_period": 4.0e-4}, "control_period", "lower the gains"),
    ({"estimator.initial_stiffness": 5.0e4, "estimator.stiffness_max": 3.0e4}, "estimator.initial_stiffness", "widen"),
    ({"inner.beta_1_initial": 5.0e6}, "inner.beta_1_initial", "widen the bounds"),
    ({"outer.damping_mode": "fixed", "outer.impedance.damping": 50.0}, "outer.impedance.damping", "raise it"),
    ({"outer.damping_mode": "variable", "outer.variable.initial": 10.0}, "outer.variable.initial", "raise it"),
    # the paper's backstepping limit-cycles with a 150 Hz valve (measured: below ~220 Hz at these gains)
    ({"valve.natural_frequency": 150.0}, "inner.law", "use inner.law classical"),
    ({"inner.valve_natural_frequency": 150.0, "inner.law": "backstepping"}, "inner.law", "lower the gains"),
    # the classical law with a position gain beyond what the valve allows (modelled margins)
    ({"inner.valve_natural_frequency": 150.0, "inner.classical.position_gain": 600.0}, "inner.classical.position_gain", "lower"),
])
def test_rejected_with_a_reason(values, field, hint):
    base = RigConfig()
    with pytest.raises(ParameterError) as info:
        base.with_values(values)
    assert info.value.name == field and hint in info.value.reason
    assert base == RigConfig()  # nothing changed


def test_a_longer_period_is_fine_with_a_lower_bandwidth():
    assert RigConfig().with_values({"observer.bandwidth": 500.0, "control_period": 4.5e-4}).run.control_period == 4.5e-4


def test_the_valve_guard_follows_the_valve_and_the_gains():
    """Backstepping is accepted with a 300 Hz valve; lower gains (measured: stable at 100 Hz) accept a 150 Hz
    valve; the classical law (auto) accepts the 150 Hz valve with the automatic design."""
    RigConfig().with_values({"valve.natural_frequency": 300.0})
    RigConfig().with_values({"valve.natural_frequency": 150.0, "inner.k_1": 500.0, "inner.k_2": 500.0,
                             "inner.k_3": 750.0})
    cfg = RigConfig().with_values({"valve.natural_frequency": 150.0, "inner.valve_natural_frequency": 150.0})
    assert cfg.inner.resolved_law == "classical"
