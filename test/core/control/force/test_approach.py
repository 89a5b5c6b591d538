"""Approach guard (core.control.force.approach) and the bumpless impedance state (core.control.force.controller), without the plant."""

import math

import pytest

from hydraulic_loading.core.control.force.approach import ApproachGuard, ApproachLimits
from hydraulic_loading.core.control.force.controller import ImpedanceController
from hydraulic_loading.core.control.spectra import build_spectrum
from hydraulic_loading.core.params import EstimatorParams, OuterParams, SafetyParams, SpectrumParams

DT = 2e-4
LIMITS = ApproachLimits(speed=0.3, contact_speed=0.05, deceleration=5.0, margin=0.01, loading_speed=0.2)


def test_guard_limits_speed_and_brakes_before_the_estimated_contact():
    g = ApproachGuard(LIMITS)
    x = g.limit(DT, 0.0, 0.1, False, 0.0, 1000.0)
    speeds = []
    for _ in range(5000):
        nxt = g.limit(DT, 1.0, 0.1, False, 0.0, 1000.0)  # the law asks for far beyond the specimen
        speeds.append((nxt - x) / DT)
        x = nxt
        if x >= 0.09:
            break
    assert max(speeds) <= LIMITS.speed + 1e-9
    assert speeds[-1] == pytest.approx(LIMITS.contact_speed, rel=0.05)  # at the braking point
    assert g.limit(DT, x - 0.01, 0.1, False, 0.0, 1000.0) == x - 0.01  # moving away is never limited


def test_guard_limits_first_loading_then_lets_go():
    g = ApproachGuard(LIMITS)
    g.limit(DT, 0.1, 0.1, True, 10.0, 1000.0)
    assert g.limit(DT, 0.2, 0.1, True, 10.0, 1000.0) == pytest.approx(0.1 + LIMITS.loading_speed * DT)
    assert g.limit(DT, 0.2, 0.1, True, 990.0, 1000.0) == 0.2  # the load is reached: inactive from here
    assert g.done and g.limit(DT, 0.5, 0.1, False, 0.0, 1000.0) == 0.5


def _outer(law: str, initial_state: str = "measured", protect: bool = False) -> ImpedanceController:
    c = ImpedanceController(OuterParams(damping_mode=law, initial_state=initial_state), EstimatorParams(),
                            build_spectrum(SpectrumParams(kind="constant", level=1000.0)))
    c.set_protection(SafetyParams(approach_protection=protect))
    return c


@pytest.mark.parametrize("law", ["fixed", "variable"])
def test_measured_start_and_reset_never_step_the_command(law):
    c = _outer(law)
    x0 = 0.02
    first = c.step(DT, 0.0, x0, 0.0).position_command
    assert first == pytest.approx(x0, abs=1e-12)
    ref = _outer(law, "reference").step(DT, 0.0, x0, 0.0).position_command
    assert ref == pytest.approx(1000.0 / 2e4 + 0.095, abs=1e-3)  # e(0) = 0: the command jumps to x_r
    prev = first
    for k in range(1, 200):
        if k == 50:
            c.set_action("hold", k * DT, 5000.0)
        if k == 120:
            c.set_action("none", k * DT, 5000.0)  # reset after the hold: resume from the held command
        cmd = c.step(DT, k * DT, x0, 0.0).position_command
        assert abs(cmd - prev) <= 2.0 * DT  # never a step: at most 2 m/s x T_s (the variable law's own speed)
        prev = cmd


def test_out_of_contact_estimate_jump_is_absorbed():
    c = _outer("fixed")
    a = c.step(DT, 0.0, 0.0, 0.0).position_command
    c.estimator.stiffness = 1e4  # x_r = F_r / K_m_hat + x_e_hat jumps by 50 mm
    b = c.step(DT, DT, 0.0, 0.0).position_command
    assert abs(b - a) < 1e-4


def test_hold_backs_off_an_overload_only():
    c = _outer("fixed")
    c.set_protection(SafetyParams(contact_overshoot_pct=2.0))
    for k in range(10):
        c.step(DT, k * DT, 0.0, 0.0)
    c.set_action("hold", 10 * DT, 5000.0)
    held = c.step(DT, 11 * DT, 0.0, 1010.0).position_command  # within the bound: held still
    again = c.step(DT, 12 * DT, 0.0, 1010.0).position_command
    assert again == held
    backed = c.step(DT, 13 * DT, 0.0, 1500.0).position_command  # overloaded: back off at unload_rate / K_m_hat
    assert backed == pytest.approx(held - DT * 5000.0 / c.estimator.stiffness)
    assert math.isfinite(backed)
