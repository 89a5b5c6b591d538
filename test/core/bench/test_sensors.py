"""Sensor models (core.bench.sensors): noise, offset, ADC quantization and clipping, bandwidth, seeding."""

import math
import random

import numpy as np
import pytest

from hydraulic_loading.core.bench.sensors import SensorBank, SensorChannel
from hydraulic_loading.core.params import SensorParams
from hydraulic_loading.scenarios import sensor_profile

DT = 2e-4


def test_quantization_is_mid_tread_and_clips_at_the_range():
    ch = SensorChannel(0.0, 0.0, 16, -5000.0, 5000.0, math.inf)
    lsb = 10000.0 / 2**16
    rng = random.Random(0)
    assert ch.measure(DT, 0.4 * lsb, rng) == 0.0  # zero is a level
    assert ch.measure(DT, 0.6 * lsb, rng) == pytest.approx(lsb)
    assert ch.measure(DT, 1e6, rng) == pytest.approx(5000.0)  # clipped to the range
    assert ch.measure(DT, -1e6, rng) == pytest.approx(-5000.0)


def test_noise_offset_and_seed():
    ch = SensorChannel(1.0, 20.0, 0, -5000.0, 5000.0, math.inf)
    rng = random.Random(4)
    x = np.array([ch.measure(DT, 100.0, rng) for _ in range(20000)])
    assert x.mean() == pytest.approx(120.0, abs=0.05)  # 5 sigma / sqrt(n) = 0.035
    assert x.std() == pytest.approx(1.0, rel=0.03)
    a = SensorBank(SensorParams(force_noise_std=1.0), 7).measure(DT, 0.0, 0.0, 0.0, 0.0)
    b = SensorBank(SensorParams(force_noise_std=1.0), 7).measure(DT, 0.0, 0.0, 0.0, 0.0)
    assert a == b


def test_bandwidth_is_a_first_order_lag():
    ch = SensorChannel(0.0, 0.0, 0, -1.0, 1.0, 100.0)
    rng = random.Random(0)
    ch.measure(DT, 0.0, rng)  # starts at the first true value
    tau = 1.0 / (2 * math.pi * 100.0)
    y = [ch.measure(DT, 1.0, rng) for _ in range(int(round(tau / DT)))]
    assert y[-1] == pytest.approx(1.0 - math.exp(-1.0), abs=0.02)  # 63 % after one time constant


def test_profiles_layer_and_ideal_passes_through():
    r1 = sensor_profile("realistic")
    assert r1["sensors.force_noise_std"] == 1.0 and r1["sensors.force_bits"] == 16
    assert sensor_profile("r2")["sensors.force_noise_std"] == 2.0
    bank = SensorBank(SensorParams(), 0)
    assert bank.measure(DT, 0.1, 5.0, 6e6, 4e6) == (0.1, 5.0, 6e6, 4e6)
