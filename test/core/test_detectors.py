"""Noise-aware detectors: tare, contact detection, RLS change detection, the variable law's switch.

Every false-alarm claim is checked on seeded Gaussian noise with the realistic sigma (1 N) or twice it.
"""

import math
import random

import numpy as np
import pytest

from hydraulic_loading.core.contact import ContactDetector
from hydraulic_loading.core.estimator import RLSEstimator
from hydraulic_loading.core.outer import rate_noise
from hydraulic_loading.core.params import EstimatorParams
from hydraulic_loading.core.tare import LoadCellTare

DT = 2e-4


def test_tare_measures_offset_and_sigma():
    rng = random.Random(1)
    tare = LoadCellTare(0.1, 0.0)
    while not tare.frozen:
        tare.step(DT, 20.0 + rng.gauss(0.0, 1.0))
    assert tare.n == 500
    assert tare.offset == pytest.approx(20.0, abs=5 / math.sqrt(500))
    assert tare.sigma == pytest.approx(1.0, rel=0.15)


@pytest.mark.parametrize("sigma", [1.0, 2.0])
def test_contact_detector_has_no_false_contact_on_noise(sigma):
    rng = random.Random(2)
    det = ContactDetector(1.0, 5.0, 3)
    hits = sum(det.step(rng.gauss(0.0, sigma), sigma) for _ in range(200_000))  # 40 s at 5 kHz
    assert hits == 0
    paper = ContactDetector(1.0, 0.0, 1)  # the paper's "F_1 > 1 N": noise crosses it at once
    assert sum(paper.step(rng.gauss(0.0, sigma), sigma) for _ in range(1000)) > 0


def test_contact_detector_sees_a_real_contact_quickly():
    det = ContactDetector(1.0, 5.0, 3)
    rng = random.Random(3)
    for k in range(200):  # a ramp of 23 kN/s (1 m/s into K_m): 4.6 N per sample
        if det.step(4.6 * k + rng.gauss(0.0, 1.0), 1.0):
            break
    assert k <= 5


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
