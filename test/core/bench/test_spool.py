"""Servo-valve spool dynamics (core.bench.plant): the static default, the second-order lag, the stroke, the null bias."""

import cmath
import math

import pytest

from hydraulic_loading.core.bench.plant import BenchPlant
from hydraulic_loading.core.params import PlantParams, ValveParams

QUIET = PlantParams(disturbance_amplitude=0.0)
DT = 2e-4


def test_static_valve_is_the_default_and_unchanged():
    """ValveParams() is the paper's static valve: a plant built with it steps exactly as one without."""
    a, b = BenchPlant(QUIET), BenchPlant(QUIET, valve=ValveParams())
    for k in range(500):
        u = 2.0 * math.sin(0.01 * k)
        a.step(DT, u)
        b.step(DT, u)
    assert (a.position, a.velocity, a.load_pressure) == (b.position, b.velocity, b.load_pressure)
    assert b.spool == pytest.approx(2.0 * math.sin(0.01 * 499))


def test_spool_step_response_is_second_order():
    """After a command step the spool follows 1 - e^(-zeta w t)(cos(w_d t) + zeta/sqrt(1-zeta^2) sin(w_d t))."""
    vp = ValveParams(natural_frequency=150.0, damping_ratio=0.7)
    plant = BenchPlant(QUIET, valve=vp)
    w, z = vp.omega, vp.damping_ratio
    wd = w * math.sqrt(1 - z * z)
    for k in range(1, 60):
        plant.step(DT, 1.0)
        t = k * DT
        exact = 1 - math.exp(-z * w * t) * (math.cos(wd * t) + z / math.sqrt(1 - z * z) * math.sin(wd * t))
        assert plant.spool == pytest.approx(exact, abs=1e-6)  # RK4 at 0.1 ms sub-steps, w h = 0.09


@pytest.mark.parametrize("frequency", [30.0, 150.0, 400.0])
def test_spool_frequency_response_matches_the_model(frequency):
    """Driven by a sine (ZOH at 5 kHz), the spool's amplitude and phase match ValveParams.response
    within the ZOH's half-period delay."""
    vp = ValveParams(natural_frequency=150.0, damping_ratio=0.7)
    plant = BenchPlant(QUIET, valve=vp)
    n_settle, n = 2000, 5000
    acc = 0j
    for k in range(n_settle + n):
        plant.step(DT, 0.5 * math.sin(2 * math.pi * frequency * k * DT))
        if k >= n_settle:  # spool after step k, i.e. at t = (k + 1) DT
            acc += plant.spool * cmath.exp(-2j * math.pi * frequency * (k + 1) * DT)
    measured = acc * 2 / n / (0.5 / 1j)
    zoh = cmath.exp(-1j * math.pi * frequency * DT)  # the held input lags half a period
    expected = vp.response(frequency) * zoh
    assert abs(measured) == pytest.approx(abs(expected), rel=0.02)
    assert cmath.phase(measured / expected) == pytest.approx(0.0, abs=0.02)


def test_spool_stops_at_its_stroke():
    """A spool driven beyond its stroke stops at +-u_max and the flow saturates there."""
    vp = ValveParams(natural_frequency=150.0, damping_ratio=0.2)  # underdamped: it would overshoot
    plant = BenchPlant(QUIET, valve=vp)
    peak = 0.0
    for _ in range(200):
        plant.step(DT, QUIET.valve_input_limit)
        peak = max(peak, plant.spool)
    assert peak == pytest.approx(QUIET.valve_input_limit)


def test_null_bias_drifts_the_piston_at_zero_command():
    """A spool off centre by u_0 moves the free piston at the velocity its flow gives, k_t u_0 sqrt(P_s) / A_p."""
    vp = ValveParams(natural_frequency=150.0, null_bias=0.05)
    plant = BenchPlant(QUIET, valve=vp)
    for _ in range(2500):
        plant.step(DT, 0.0)
    p = QUIET
    v_free = p.valve_flow_gain * 0.05 * math.sqrt(p.supply_pressure) / p.piston_area
    assert plant.velocity == pytest.approx(v_free, rel=0.02)
