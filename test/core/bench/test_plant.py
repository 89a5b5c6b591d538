"""Bench physics: equilibrium, valve law, contact, energy, RK4 order."""

import math
from dataclasses import replace

import pytest

from hydraulic_loading.core.bench.plant import BenchPlant, PlantInputError
from hydraulic_loading.core.params import PlantParams, SensorParams

QUIET = PlantParams(disturbance_amplitude=0.0)


def test_static_equilibrium_in_contact():
    """At rest in contact, with the valve flow balancing leakage, nothing moves and F = K_m (x - x_e)."""
    p = QUIET
    plant = BenchPlant(p)
    x = p.contact_position + 0.02
    k_m = p.combined_stiffness
    f1 = k_m * (x - p.contact_position)
    p_l = f1 / p.piston_area
    u = p.leakage_coefficient * p_l / (p.valve_flow_gain * math.sqrt(p.supply_pressure - p_l))
    plant.position, plant.load_pressure = x, p_l
    for _ in range(1000):
        plant.step(2e-4, u)
    assert plant.position == pytest.approx(x, abs=1e-9)
    assert abs(plant.velocity) < 1e-9
    assert plant.measure().force == pytest.approx(k_m * (plant.position - p.contact_position), rel=1e-12)
    assert plant.measure().force == pytest.approx(f1, rel=1e-6)


def test_valve_flow_is_linear_in_u_and_square_root_in_pressure_drop():
    p = QUIET
    plant = BenchPlant(p)
    c = 4 * p.bulk_modulus / p.total_volume

    def flow(u, p_l):
        _, _, dp = plant.derivatives(0.0, -1.0, 0.0, p_l, u)
        return dp / c + p.leakage_coefficient * p_l

    ps = p.supply_pressure
    assert flow(4.0, 0.0) == pytest.approx(4 * flow(1.0, 0.0), rel=1e-12)
    assert flow(1.0, 0.75 * ps) == pytest.approx(0.5 * flow(1.0, 0.0), rel=1e-12)  # sqrt(Ps - PL)
    assert flow(-1.0, 0.75 * ps) == pytest.approx(-math.sqrt(1.75) * flow(1.0, 0.0), rel=1e-12)  # sqrt(Ps + PL)
    assert flow(1.0, 0.0) == pytest.approx(p.valve_flow_gain * math.sqrt(ps), rel=1e-12)
    assert abs(flow(1.0, 1.2 * ps)) < 1e-18  # no reverse flow through the edge (leakage term cancels)


def test_no_contact_force_in_free_space():
    plant = BenchPlant(QUIET)
    for x in (-0.5, 0.0, 0.05, QUIET.contact_position):
        assert plant.contact_force(x, 0.0) == 0.0
    plant.position = QUIET.contact_position - 1e-6
    assert plant.measure().force == 0.0
    assert plant.contact_force(QUIET.contact_position + 0.01, 0.0) == pytest.approx(QUIET.combined_stiffness * 0.01)


def _energy(plant: BenchPlant) -> float:
    p = plant.params
    k_m, x_e = plant.environment(plant.time)
    spring = 0.5 * k_m * (plant.position - x_e) ** 2 if plant.position > x_e else 0.0
    hydraulic = 0.5 * p.total_volume / (4 * p.bulk_modulus) * plant.load_pressure**2
    return plant.kinetic_energy() + hydraulic + spring


@pytest.mark.parametrize("start", [0.0, 0.095])
def test_energy_never_grows_with_valve_closed(start):
    """With u = 0 and no disturbance, kinetic + hydraulic + spring energy only dissipates."""
    plant = BenchPlant(replace(QUIET, initial_position=start))
    plant.velocity = 1.0
    e0 = ke0 = _energy(plant)
    prev = e0
    for _ in range(2000):
        plant.step(2e-4, 0.0)
        e = _energy(plant)
        assert e <= prev * (1 + 1e-9) + 1e-12
        prev = e
    assert plant.kinetic_energy() < ke0
    assert prev < 0.9 * e0


def test_rk4_converges_at_fourth_order():
    def final(substep):
        plant = BenchPlant(replace(PlantParams(), max_substep=substep))
        for k in range(400):
            plant.step(1e-4, 8.0 * math.sin(40 * k * 1e-4))
        return plant.position, plant.load_pressure

    ref = final(1e-4 / 64)
    errs = [abs(final(1e-4 / m)[1] - ref[1]) for m in (1, 2, 4)]
    assert errs[0] > 0
    assert errs[0] / errs[1] > 10  # 2^4 = 16 for a fourth-order method
    assert errs[1] / errs[2] > 10


def test_substeps_never_exceed_limit():
    plant = BenchPlant(replace(PlantParams(), max_substep=0.5e-4))
    plant.step(2e-4, 1.0)
    assert plant.time == pytest.approx(2e-4)


def test_bad_inputs_raise():
    plant = BenchPlant(PlantParams())
    with pytest.raises(PlantInputError):
        plant.step(2e-4, math.nan)
    with pytest.raises(PlantInputError):
        plant.step(-1.0, 0.0)


def test_valve_input_is_limited():
    a, b = BenchPlant(PlantParams()), BenchPlant(PlantParams())
    a.step(2e-4, 100.0)
    b.step(2e-4, PlantParams().valve_input_limit)
    assert a.load_pressure == b.load_pressure


def test_stiffness_schedule():
    p = replace(PlantParams(), stiffness_step_time=5.0, stiffness_step_value=1.5e5,
                stiffness_degradation_start=8.0, stiffness_degradation_rate=1e4)
    plant = BenchPlant(p)
    assert plant.specimen_stiffness(4.99) == 1e5
    assert plant.specimen_stiffness(5.0) == 1.5e5
    assert plant.specimen_stiffness(9.0) == pytest.approx(1.4e5)
    assert plant.environment(6.0)[0] == pytest.approx(25000.0)


def test_noise_is_seeded_and_off_by_default():
    clean = BenchPlant(PlantParams()).measure()
    assert clean.position == 0.0 and clean.force == 0.0
    noisy = SensorParams(position_noise_std=1e-6, force_noise_std=0.1)
    a = [BenchPlant(replace(PlantParams(), seed=3), noisy).measure().position for _ in range(2)]
    assert a[0] == a[1] != 0.0
