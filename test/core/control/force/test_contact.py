"""Contact detection in units of sigma_F (core.control.force.contact): false-alarm behaviour on noise, detection delay,
hysteresis."""

import random

import pytest

from hydraulic_loading.core.control.force.contact import ContactDetector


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


def test_contact_has_hysteresis():
    """Leaving contact needs the force below half the on-level for ``persistence`` samples in a row."""
    det = ContactDetector(1.0, 5.0, 3)
    for _ in range(3):
        det.step(10.0, 1.0)
    assert det.in_contact
    for f in (3.0, 3.0, 3.0, 2.0, 2.0):  # between on/2 = 2.5 and on = 5: stays in contact
        det.step(f, 1.0)
    assert det.in_contact
    for _ in range(3):
        det.step(1.0, 1.0)
    assert not det.in_contact
