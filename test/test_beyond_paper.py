"""The scheduled damping mode and the RLS estimator against the goals of "beat the paper" (offline runner,
0.2 ms, the four scenario files unchanged, environment unknown: K_m_hat(0) = 2e4, x_e_hat(0) = 0.095)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from hydraulic_loading.core.analysis.metrics import LoadEvent, event_metrics
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario

pytestmark = pytest.mark.slow  # whole-run studies (make test runs them, make check does not)


@pytest.fixture(scope="module")
def runs():
    out = {}
    for case in ("constant_force", "stiffness_change", "step_spectrum", "sine"):
        config, _ = load_scenario(case)
        assert config.outer.damping_mode == "scheduled"  # the default for users
        out[case] = simulate(config)
    return out


def test_constant_force_goals(runs):
    h = runs["constant_force"].metrics["headline"]
    assert h["overshoot_pct"] <= 0.1
    assert h["settling_time_s"] <= 0.20  # counted from t = 0, approach included
    assert h["peak_contact_overshoot_n"] <= 1.0
    assert h["steady_state_error_n"] <= 0.005


def test_stiffness_change_recovery(runs):
    h = runs["stiffness_change"].metrics["headline"]
    assert h["overshoot_pct"] == pytest.approx(8.33, abs=0.05)  # the physical floor (E17)
    assert h["settling_time_s"] <= 0.015  # back within +-2 % of 200 N
    assert h["steady_state_error_n"] <= 0.005


def test_step_goals(runs):
    h = runs["step_spectrum"].metrics["headline"]
    assert h["overshoot_pct"] <= 0.2 and h["settling_time_s"] <= 0.05
    for ev in runs["step_spectrum"].metrics["events"]:
        assert ev["steady_state_error_n"] <= 0.005, ev


def test_sine_goals(runs):
    h = runs["sine"].metrics["headline"]
    assert h["max_error_n"] <= 0.3 and h["mean_error_n"] <= 0.2 and h["std_error_n"] <= 0.2


def _converged_after(t, est, truth, tol, start, end=None):
    sel = slice(start, end)
    ok = tol(est[sel], truth[sel])
    bad = np.flatnonzero(~ok)
    return 0.0 if bad.size == 0 else float(t[start + bad[-1] + 1] - t[start])


def test_estimator_identifies_the_specimen_under_sine_loading(runs):
    s = runs["sine"].series
    first = int(np.flatnonzero(s["position"] > s["contact_position_true"])[0])
    both = (np.abs(s["stiffness_estimate"] - s["stiffness_true"]) <= 0.02 * s["stiffness_true"]) & (
        np.abs(s["contact_position_estimate"] - s["contact_position_true"]) <= 0.5e-3)
    bad = np.flatnonzero(~both[first:])
    assert bad.size == 0 or s["time"][first + bad[-1] + 1] - s["time"][first] <= 0.1


def test_estimator_follows_a_stiffness_change(runs):
    s = runs["stiffness_change"].series
    k = int(round(5.0 / 2e-4))
    t_in = _converged_after(s["time"], s["stiffness_estimate"], s["stiffness_true"],
                            lambda e, tr: np.abs(e - tr) <= 0.02 * tr, k)
    assert t_in <= 0.05


def test_the_old_start_is_one_option_away():
    config, _ = load_scenario("constant_force", {"outer.damping_mode": "fixed", "duration": 1.0, "safety.enforce": False,
                                                  "outer.initial_state": "reference"})
    assert simulate(config).metrics["headline"]["overshoot_pct"] > 20  # e(0) = 0: the command steps and rams


def _approach(case_over: dict, noise: bool) -> tuple[float, float, float]:
    over = {"duration": 1.5, **case_over}
    if noise:
        over.update({"sensors.force_noise_std": 0.05, "sensors.position_noise_std": 5e-7, "plant.seed": 2})
    config, _ = load_scenario("constant_force", over)
    s = simulate(config).series
    assert np.all(np.isfinite(s["force"])) and np.max(np.abs(s["valve_voltage"])) <= 10.0
    true_force = np.maximum(s["stiffness_true"] * (s["position"] - s["contact_position_true"]), 0.0)
    m = event_metrics(s["time"], true_force, s["force_reference"], LoadEvent("approach", 0.0, 0.0, 1000.0), 1.5)
    return m.overshoot_pct, m.steady_state_error_n, float(np.max(true_force))


@pytest.mark.parametrize("k1, x_e", [(5e4, 0.09), (3e5, 0.105)])
def test_robust_with_sensor_noise(k1, x_e):
    """Specimen 5e4-3e5 N/m, contact 0.09-0.105 m, noise 0.05 N / 0.5 um: true-force overshoot <= 1 %,
    steady-state error of the true force <= 0.01 N."""
    overshoot, sse, _ = _approach({"plant.specimen_stiffness": k1, "plant.contact_position": x_e}, noise=True)
    assert overshoot <= 1.0 and sse <= 0.01


@pytest.mark.parametrize("k1, x_e", list(itertools.product((2e4, 5e5), (0.05, 0.15))))
def test_robustness_sweep_corners(k1, x_e):
    """The sweep's corners (bench/robustness.py runs the full grid): no divergence, and the contact force
    never exceeds the reference by more than the approach-protection limit (2 %)."""
    overshoot, _, peak = _approach({"plant.specimen_stiffness": k1, "plant.contact_position": x_e}, noise=False)
    assert peak <= 1020.0 and overshoot <= 2.0
