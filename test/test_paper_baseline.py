"""The paper's laws, faithfully (issue 9): bumpless start, approach protection, no overloaded hold."""

from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

from hydraulic_loading.paper import CASES, max_valve_speed
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario

pytestmark = pytest.mark.slow  # whole-run studies (make test runs them, make check does not)

DT = 2e-4


def _run(over: dict):
    config, _ = load_scenario(over.pop("case", "constant_force"), over)
    return config, simulate(config)


@pytest.mark.parametrize("law", ["fixed", "variable"])
def test_measured_start_begins_at_the_piston(law):
    config, res = _run({"outer.damping_mode": law, "duration": 0.3})
    s = res.series
    assert abs(s["raw_position_command"][0] - s["measured_position"][0]) <= 1e-12
    # out of contact the command moves no faster than the approach limit (one sample of slack for rounding)
    out = s["in_contact"] < 0.5
    steps = np.diff(s["raw_position_command"])[out[1:]]
    assert np.max(steps) <= config.safety.approach_speed * DT * (1 + 1e-9)


def test_fixed_law_approaches_at_the_impedance_speed():
    """As published (no protection), the fixed law's approach is the impedance's own: F_r / B_d ~ 0.2 m/s,
    not the valve's top speed; e(0) = 0 (``reference``) gives the old ramming start back."""
    config, res = _run({"outer.damping_mode": "fixed", "safety.enforce": False, "duration": 1.0})
    v_top = max_valve_speed(config.plant)
    v = res.metrics["contact"]["impact_velocity_m_s"]
    expected = config.spectrum.level / config.outer.impedance.damping
    assert v == pytest.approx(expected, rel=0.15) and v < 0.25 * v_top
    _, old = _run({"outer.damping_mode": "fixed", "safety.enforce": False, "duration": 1.0,
                   "outer.initial_state": "reference"})
    assert old.metrics["contact"]["impact_velocity_m_s"] > 0.9 * v_top
    assert old.metrics["headline"]["overshoot_pct"] > 40.0


def _default_case(job):
    case, law = job
    config, res = _run({"case": case, "outer.damping_mode": law})
    return case, law, config.spectrum.level, res.metrics, res.extra.get("trips", [])


def test_every_law_every_case_protected_by_default():
    jobs = [(c, law) for c in CASES for law in ("fixed", "variable", "scheduled")]
    with ProcessPoolExecutor(2) as pool:
        results = list(pool.map(_default_case, jobs))
    for case, law, _level, m, trips in results:
        first_ref = 500.0 if case == "step_spectrum" else (200.0 if case == "stiffness_change" else 1000.0)
        assert m["contact"]["peak_contact_overshoot_n"] <= 0.02 * first_ref, (case, law, m["contact"])
        if case != "sine":
            assert m["headline"]["steady_state_error_n"] <= 0.05, (case, law)
        assert trips == [], (case, law, trips)


def test_a_hold_does_not_leave_the_specimen_overloaded():
    """The old start with the variable law and no approach protection overshoots; the force-error trip
    holds mid-overshoot (2.4 kN). The hold backs off until the force is within the overshoot bound."""
    config, res = _run({"outer.damping_mode": "variable", "outer.initial_state": "reference",
                        "safety.approach_protection": False, "duration": 2.0})
    trips = res.extra["trips"]
    assert any(t["action"] == "hold" for t in trips)
    s = res.series
    assert np.max(s["force"]) > 2000.0  # the overload happened
    t_hold = min(t["time"] for t in trips if t["action"] == "hold")
    late = s["time"] > t_hold + 0.5
    bound = 1000.0 * (1 + config.safety.contact_overshoot_pct / 100)
    assert np.max(s["force"][late]) <= bound
    assert np.min(s["force"][late]) > 0.5 * 1000.0  # held near the reference, not unloaded
