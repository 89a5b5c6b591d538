"""Load-cell tare (core.control.force.tare): offset and noise sigma measured in free space, on seeded noise."""

import math
import random

import pytest

from hydraulic_loading.core.control.force.tare import LoadCellTare

DT = 2e-4


def test_tare_measures_offset_and_sigma():
    rng = random.Random(1)
    tare = LoadCellTare(0.1, 0.0)
    while not tare.frozen:
        tare.step(DT, 20.0 + rng.gauss(0.0, 1.0))
    assert tare.n == 500
    assert tare.offset == pytest.approx(20.0, abs=5 / math.sqrt(500))
    assert tare.sigma == pytest.approx(1.0, rel=0.15)


def test_tare_freezes_at_contact_and_floors_sigma():
    """freeze() ends the measurement (a contact's force is no offset); sigma never falls below the floor."""
    tare = LoadCellTare(1.0, 0.3)
    for _ in range(10):
        tare.step(DT, 5.0)  # a noise-free reading: measured sigma 0, the floor holds
    assert tare.sigma == 0.3 and tare.offset == pytest.approx(5.0)
    tare.freeze()
    tare.step(DT, 500.0)
    assert tare.offset == pytest.approx(5.0) and tare.n == 10
    assert LoadCellTare(0.0, 0.2).frozen  # tare_time 0: no tare


def test_a_pre_test_zero_counts_every_reading_whatever_the_tare_time():
    """Readings of a pre-test zero (timed False) do not count against tare_time: 2 s of them at 1 N noise hold
    the offset to 1/sqrt(10 000) = 0.01 N (5 sigma: 0.05 N); the in-run window starts after them."""
    rng = random.Random(3)
    tare = LoadCellTare(0.1, 0.0)
    for _ in range(10000):
        tare.step(DT, 20.0 + rng.gauss(0.0, 1.0), timed=False)
    assert not tare.frozen and tare.n == 10000
    assert tare.offset == pytest.approx(20.0, abs=0.05)
    while not tare.frozen:
        tare.step(DT, 20.0 + rng.gauss(0.0, 1.0))
    assert tare.n == 10500
