"""Backstepping controller: projection bounds, valve limits, command shaping."""

import math
import random

import pytest

from hydraulic_loading.core.control.position.backstepping import BacksteppingController
from hydraulic_loading.core.control.position.command import CommandFilter
from hydraulic_loading.core.control.position.law import ControllerInputError, load_flow_voltage
from hydraulic_loading.core.control.position.observer import StateEstimate
from hydraulic_loading.core.params import InnerParams


def test_projection_keeps_estimates_in_bounds_under_adversarial_input():
    p = InnerParams(gamma_1=1e6, gamma_2=1e6)
    ctl = BacksteppingController(p)
    rng = random.Random(1)
    for _ in range(5000):
        est = StateEstimate(rng.uniform(-1, 1), rng.uniform(-50, 50), rng.uniform(-1e4, 1e4))
        out = ctl.step(2e-4, rng.uniform(-1, 1), est, rng.uniform(-2, 2), rng.uniform(-1e7, 1e7))
        assert p.beta_1_min <= ctl.beta_1 <= p.beta_1_max
        assert p.beta_2_min <= ctl.beta_2 <= p.beta_2_max
        assert math.isfinite(out.voltage) and abs(out.voltage) <= p.valve_input_limit
    assert ctl.beta_1 in (p.beta_1_min, p.beta_1_max) or ctl.beta_2 in (p.beta_2_min, p.beta_2_max)


def test_rejects_non_finite_input():
    ctl = BacksteppingController(InnerParams())
    with pytest.raises(ControllerInputError):
        ctl.step(2e-4, 0.0, StateEstimate(0.0, math.inf, 0.0), 0.1, 0.0)


def test_load_flow_voltage_inverts_the_valve_root():
    u = load_flow_voltage(3000.0, 2e6, 1e7)
    assert u * math.sqrt(1e7 - 2e6) == pytest.approx(3000.0)
    assert load_flow_voltage(-3000.0, 2e6, 1e7) * math.sqrt(1e7 + 2e6) == pytest.approx(-3000.0)
    assert math.isfinite(load_flow_voltage(1.0, 1e7, 1e7))  # floored root


def test_command_filter_is_unit_gain_and_smooth():
    f = CommandFilter(300.0)
    prev = None
    max_jerk_jump = 0.0
    for _ in range(2000):
        s = f.step(2e-4, 0.1)
        if prev is not None:
            max_jerk_jump = max(max_jerk_jump, abs(s[3] - prev[3]))
        prev = s
    assert s[0] == pytest.approx(0.1, rel=1e-6)
    assert abs(s[1]) < 1e-6
    # x_c''' is continuous: its change per step is bounded by w^4 * step * dt, not a jump
    assert max_jerk_jump <= 300.0**4 * 0.1 * 2e-4 * 1.01


def test_command_filter_derivatives_are_consistent():
    f = CommandFilter(200.0)
    dt = 1e-5
    for _ in range(300):
        s0 = f.step(dt, 1.0)
    s1 = f.step(dt, 1.0)
    for i in range(3):
        assert (s1[i] - s0[i]) / dt == pytest.approx(0.5 * (s0[i + 1] + s1[i + 1]), rel=1e-3)
