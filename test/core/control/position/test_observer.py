"""RBF observer: linear error poles, convergence on a real trajectory, learning stability."""

import math
from dataclasses import replace

import numpy as np
import pytest

from hydraulic_loading.core.bench.plant import BenchPlant
from hydraulic_loading.core.control.position.observer import ObserverInputError, RBFObserver, load_flow_input
from hydraulic_loading.core.params import NominalParams, ObserverParams, PlantParams


def _expm(a: np.ndarray) -> np.ndarray:
    s = 8
    m, e, term = a / 2**s, np.eye(len(a)), np.eye(len(a))
    for k in range(1, 25):
        term = term @ m / k
        e = e + term
    for _ in range(s):
        e = e @ e
    return e


def test_error_poles_are_s_plus_l0_cubed_in_the_linear_case():
    """No network, no model error: the estimation error follows e' = l0 A0 e with A0's poles at -1 (E5)."""
    l0 = 1000.0
    p = ObserverParams(bandwidth=l0, learning_rate_scale=0.0)
    obs = RBFObserver(p, NominalParams(beta_1=0.0, beta_2=0.0))
    obs.x2 = 0.3  # initial error: true state is at rest at 0
    dt, n = 1e-7, 30000  # 3 ms
    errs = []
    for k in range(n):
        obs.step(dt, 0.0, 0.0)
        if (k + 1) % 10000 == 0:
            errs.append(np.array([-obs.x1, -obs.x2, -obs.x3]))
    a0 = np.array([[-3.0, 1.0, 0.0], [-3.0, 0.0, 1.0], [-1.0, 0.0, 0.0]])
    assert np.allclose(np.linalg.eigvals(a0), -1.0, atol=1e-4)
    scale = np.array([1.0, l0, l0 * l0])
    for i, e in enumerate(errs, start=1):
        # scaled error xi = (e1, e2 / l0, e3 / l0^2) obeys xi' = l0 A0 xi  (A2)-(A3)
        expect = _expm(l0 * a0 * (i * 1e-3)) @ (np.array([0.0, -0.3, 0.0]) / scale)
        assert np.linalg.norm(expect) > 1e-5  # still far from zero: the comparison means something
        assert np.allclose(e / scale, expect, atol=2e-3 * 0.3 / l0)


def test_converges_on_a_plant_trajectory():
    """Driven plant, observer fed x_p and U only: velocity and acceleration errors become small."""
    plant = BenchPlant(PlantParams())
    obs = RBFObserver(ObserverParams())
    ps = PlantParams().supply_pressure
    dt = 2e-4
    ev, ea, vs, accs = [], [], [], []
    u = 0.0
    for k in range(5000):
        y = plant.measure()
        flow = load_flow_input(u, plant.load_pressure, ps)
        est = obs.step(dt, y.position, flow)
        truth = plant.truth()
        if k * dt > 0.2:
            ev.append(est.velocity - truth.velocity)
            ea.append(est.acceleration - truth.acceleration)
            vs.append(truth.velocity)
            accs.append(truth.acceleration)
        u = 2.0 * math.sin(2 * math.pi * 3 * k * dt)
        plant.step(dt, u)
    rms = lambda x: float(np.sqrt(np.mean(np.square(x))))  # noqa: E731
    assert rms(ev) < 0.01 * rms(vs)
    assert rms(ea) < 0.05 * rms(accs)


def test_learning_reduces_the_error_of_a_wrong_nominal_model():
    """With the nominal model off by 30 %, the network's learning shrinks the velocity error."""
    def run(scale):
        p = replace(ObserverParams(), learning_rate_scale=scale)
        wrong = NominalParams(beta_1=0.7 * NominalParams().beta_1)
        plant, obs = BenchPlant(PlantParams(disturbance_amplitude=0.0)), RBFObserver(p, wrong)
        err, u = [], 0.0
        for k in range(10000):
            y = plant.measure()
            est = obs.step(2e-4, y.position, load_flow_input(u, plant.load_pressure, 1e7))
            if k > 5000:
                err.append(est.velocity - plant.velocity)
            u = 1.0 * math.sin(2 * math.pi * 2 * k * 2e-4)
            plant.step(2e-4, u)
        return float(np.sqrt(np.mean(np.square(err))))

    assert run(0.05) < 0.5 * run(0.0)


def test_rejects_non_finite_input():
    with pytest.raises(ObserverInputError):
        RBFObserver(ObserverParams()).step(2e-4, math.nan, 0.0)


def test_basis_is_bounded_and_peaks_at_centres():
    obs = RBFObserver(ObserverParams())
    h = obs.basis(0.0, 0.0)
    assert max(h) == pytest.approx(1.0)
    assert all(0.0 <= x <= 1.0 for x in obs.basis(50.0, -1e4))


def test_samples_never_given_to_the_observer_are_predicted_not_jumped():
    """A late loop hands the observer a sample n periods after the last: predicted over the gap it stays near
    the true velocity; stepped once it reads the n-period move as one period's (n times the velocity)."""
    from hydraulic_loading.core.params import NominalParams, ObserverParams
    from hydraulic_loading.core.stages import ObserverStage

    dt, v, n = 2e-4, 0.5, 10
    p, free = ObserverParams(), NominalParams(beta_1=0.0, beta_2=0.0)  # a free mass, driven by nothing: x = v t

    def run(skip: bool) -> float:
        st = ObserverStage(p, free)
        st.observer.x2 = v
        for k in range(200):
            st.step(dt, v * k * dt)
        if skip:
            st.skip(dt, n - 1)
        return st.step(dt, v * (200 + n - 1) * dt).velocity

    assert abs(run(True) - v) < 0.05 * v
    assert abs(run(False) - v) > 0.5 * v
