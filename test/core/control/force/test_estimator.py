"""Environment estimator (34): gating, force fit, what parameter convergence really holds (E13)."""

import math
import random

import pytest

from hydraulic_loading.core.control.force.estimator import EnvironmentEstimator, RLSEstimator
from hydraulic_loading.core.params import EstimatorParams

DT = 2e-4

K_M, X_E = 23076.923, 0.1


def test_no_update_in_free_space():
    est = EnvironmentEstimator(EstimatorParams())
    for k in range(1000):
        est.step(2e-4, 0.05 + 1e-5 * k, 0.0)
    assert est.stiffness == EstimatorParams().initial_stiffness
    assert est.contact_position == EstimatorParams().initial_contact_position


def test_force_estimate_converges_to_measured_force():
    est = EnvironmentEstimator(EstimatorParams())
    xp = X_E + 0.0433
    for _ in range(20000):
        out = est.step(2e-4, xp, K_M * (xp - X_E))
    assert abs(out.force_error) < 1e-6
    assert est.stiffness * (xp - est.contact_position) == pytest.approx(K_M * (xp - X_E), abs=1e-6)


def test_parameters_do_not_converge_even_under_sine_excitation():
    """Finding (E13): with the paper's gains and a 1 Hz sine, the force fit holds to ~1 N while
    K_m_hat stays ~12 % low; it moves toward the truth, but only ~0.02 N/m per second."""
    est = EnvironmentEstimator(EstimatorParams())
    peak = 0.0
    k_at = {}
    for k in range(int(60 / 2e-4)):
        t = k * 2e-4
        xp = X_E + 0.0433 + 0.0217 * math.sin(2 * math.pi * t)
        out = est.step(2e-4, xp, K_M * (xp - X_E))
        if t > 30:
            peak = max(peak, abs(out.force_error))
        if k % int(10 / 2e-4) == 0:
            k_at[round(t)] = est.stiffness
    assert peak < 2.0  # the force is fitted
    assert abs(est.stiffness - K_M) / K_M > 0.10  # the stiffness is not found
    assert k_at[50] > k_at[20]  # but it drifts the right way (no discretisation bias)
    assert (k_at[50] - k_at[20]) / 30 < 1.0  # ... at < 1 N/m per second


def test_stiffness_stays_in_bounds():
    p = EstimatorParams(stiffness_min=1e4, stiffness_max=3e4, gamma_3=1e-7)
    est = EnvironmentEstimator(p)
    for _ in range(1000):
        est.step(2e-4, 0.2, 1e6)
    assert est.stiffness == 3e4


def _rls():
    from hydraulic_loading.core.control.force.estimator import RLSEstimator

    return RLSEstimator(EstimatorParams(method="rls"))


def test_rls_identifies_stiffness_and_contact_position():
    est = _rls()
    for k in range(200):  # 40 ms of a 1 Hz, 21.7 mm sine around 0.143 m
        xp = X_E + 0.0433 + 0.0217 * math.sin(2 * math.pi * k * 2e-4)
        est.step(2e-4, xp, K_M * (xp - X_E))
    assert est.stiffness == pytest.approx(K_M, rel=1e-6)
    assert est.contact_position == pytest.approx(X_E, abs=1e-8)


def test_rls_confidence_reflects_excitation():
    static, moving = _rls(), _rls()
    for k in range(2000):
        static.step(2e-4, 0.14, K_M * 0.04)
        xp = 0.14 + 0.01 * math.sin(2 * math.pi * k * 2e-4)
        moving.step(2e-4, xp, K_M * (xp - X_E))
    assert moving.confidence()[0] < 0.01 * static.confidence()[0]  # K_m is only known once the load moved


def test_rls_resets_and_relearns_after_a_stiffness_jump():
    est = _rls()
    for k in range(500):
        xp = 0.14 + 0.005 * math.sin(2 * math.pi * 5 * k * 2e-4)
        est.step(2e-4, xp, K_M * (xp - X_E))
    new_k = 25000.0
    for k in range(500, 1000):
        xp = 0.14 + 0.005 * math.sin(2 * math.pi * 5 * k * 2e-4)
        est.step(2e-4, xp, new_k * (xp - X_E))
    assert est.resets >= 1
    assert est.stiffness == pytest.approx(new_k, rel=1e-3)


def test_auto_method_keeps_the_paper_law_with_the_paper_laws():
    from hydraulic_loading.core.control.force.controller import FORCE_LAWS
    from hydraulic_loading.core.control.force.estimator import EnvironmentEstimator, RLSEstimator, make_estimator

    def auto(law):
        return make_estimator(EstimatorParams(), FORCE_LAWS[law].estimator)

    assert isinstance(auto("fixed"), EnvironmentEstimator)
    assert isinstance(auto("variable"), EnvironmentEstimator)
    assert isinstance(auto("scheduled"), RLSEstimator)
    assert isinstance(make_estimator(EstimatorParams(method="rls"), "gradient"), RLSEstimator)  # explicit wins


def test_rls_has_no_false_change_under_a_noisy_static_load():
    rng = random.Random(4)
    est = RLSEstimator(EstimatorParams(initial_stiffness=23077.0, initial_contact_position=0.1))
    x = 0.1 + 1000.0 / 23077.0
    before = None
    for k in range(55_000):  # 1 s of 1 mm sine motion to identify, then 10 s static at 1000 N; 1 N, 2 um noise
        xt = x + 1e-3 * math.sin(2 * math.pi * k * DT) * (k < 5000)
        est.step(DT, xt + rng.gauss(0.0, 2e-6), 23077.0 * (xt - 0.1) + rng.gauss(0.0, 1.0), True, 1.0)
        if k == 5000:
            before = est.resets  # the start (b(0) = 0 against 1000 N) is a real change
    assert est.resets == before
    assert abs(est.stiffness / 23077.0 - 1.0) < 0.02


def test_rls_detects_a_stiffness_jump_on_noise():
    rng = random.Random(5)
    est = RLSEstimator(EstimatorParams(initial_stiffness=23077.0, initial_contact_position=0.1))
    x = 0.1 + 200.0 / 23077.0
    for k in range(10_000):
        k_m = 23077.0 if k < 5000 else 25000.0
        est.step(DT, x, k_m * (x - 0.1) + rng.gauss(0.0, 1.0), True, 1.0)
    assert est.resets == 1


@pytest.mark.slow
def test_rls_keeps_what_the_loading_taught_under_a_static_load():
    """A static load carries no information about K_m: 10 s of it (1 N, 2 um noise) after a 50 ms loading ramp
    to 1000 N must not let noise walk K_m_hat away from where the ramp left it. Over 5 seeds the final error's
    RMS stays within 1.3x the estimator's own std after the ramp (with forgetting bounded only at 0.2 % of
    K_m it was 1.8x)."""
    k_true, x_e, n_ramp = 23077.0, 0.1, 250
    final, stds = [], []
    for seed in range(5):
        rng = random.Random(seed)
        est = RLSEstimator(EstimatorParams(initial_stiffness=2e4, initial_contact_position=0.095))
        x1 = x_e + 1000.0 / k_true
        for k in range(n_ramp + 50_000):
            xt = x_e + (x1 - x_e) * min(1.0, k / n_ramp)
            est.step(DT, xt + rng.gauss(0.0, 2e-6), k_true * (xt - x_e) + rng.gauss(0.0, 1.0), True, 1.0)
            if k == n_ramp + 500:
                stds.append(est.confidence()[0] / k_true)
        assert est.resets == 0
        final.append(est.stiffness / k_true - 1.0)
    rms = math.sqrt(sum(e * e for e in final) / len(final))
    assert rms < 1.3 * max(stds), (final, stds)


def test_rls_covariance_stays_positive_definite_through_a_long_noisy_sine():
    """10 s of the 4.4 load (1 Hz, 21.7 mm around 0.143 m, K_m and b strongly correlated) with R0.5 noise and
    forgetting: the covariance must stay symmetric positive definite (the short update form lost it by rounding
    after ~7 s: p00 < 0, the gain's sign flipped, K_m_hat ran away and a false change detection fired)."""
    rng = random.Random(8)
    est = RLSEstimator(EstimatorParams(method="rls", initial_stiffness=2e4, initial_contact_position=0.095))
    worst, asymmetric = math.inf, 0
    for k in range(50_000):
        xt = 0.1 + 0.0433 + 0.0217 * math.sin(2 * math.pi * k * DT)
        est.step(DT, xt + rng.gauss(0.0, 1e-6), 23077.0 * (xt - 0.1) + rng.gauss(0.0, 0.5), True, 0.5)
        p00, p01, p10, p11 = est.p
        asymmetric += p01 != p10
        worst = min(worst, p00, p11, (p00 * p11 - p01 * p01) / (p00 * p11) if p00 > 0 and p11 > 0 else -1.0)
    assert worst > 0.0 and asymmetric == 0
    assert est.resets == 0 and est.stiffness == pytest.approx(23077.0, rel=1e-3)
