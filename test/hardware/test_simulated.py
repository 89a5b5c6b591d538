"""The simulated hardware: in lockstep it is the offline loop step for step; a late command acts late."""

from __future__ import annotations

import pytest

from hydraulic_loading.core.config import RigConfig
from hydraulic_loading.core.loop import ControlCore, RigLoop
from hydraulic_loading.hardware import HardwareError, available, load
from hydraulic_loading.hardware.simulated import SimulatedHardware

T = 2e-4


def _config(**values):
    return RigConfig().with_values({"duration": 0.3, "sensors.force_noise_std": 1.0, "plant.seed": 2, **values})


def test_lockstep_reads_and_writes_equal_the_offline_loop_bit_for_bit():
    cfg = _config()
    ref = RigLoop(cfg)
    hw, core = SimulatedHardware(), ControlCore(cfg)
    hw.configure(cfg)
    hw.activate(0.0)
    for k in range(1000):
        r = ref.step()
        hs = hw.read(k * T)
        assert hs.periods == 1
        valve = core.step(k * T, hs.sample).valve
        hw.write(k * T, valve.voltage)
        assert hs.sample.force == r.sample.force and valve.voltage == r.valve.voltage


def test_a_command_written_half_a_period_late_acts_from_then_on():
    cfg = _config(**{"sensors.force_noise_std": 0.0})

    def moved(write_at: float) -> float:
        hw = SimulatedHardware()
        hw.configure(cfg)
        hw.activate(0.0)
        start = hw.read(0.0).truth.position
        hw.write(write_at, 5.0)
        return hw.read(T).truth.position - start

    on_time, half_late = moved(0.0), moved(0.5 * T)
    assert on_time > 0.0
    assert 0.0 < half_late < on_time  # the valve opened for part of the period only


def test_samples_nobody_read_are_taken_and_the_previous_command_holds():
    cfg = _config()
    hw = SimulatedHardware()
    hw.configure(cfg)
    hw.activate(0.0)
    hw.read(0.0)
    hw.write(0.0, 2.0)
    hs = hw.read(10.4 * T)  # the loop stalled: ten periods later
    assert hs.periods == 10 and hs.sample.time == pytest.approx(10 * T)
    ref = RigLoop(cfg)  # the same ten periods with 2 V held
    for _ in range(10):
        ref.bench.sample()
        ref.bench.advance(2.0)
    assert hs.truth.position == ref.bench.plant.truth().position


def test_a_read_again_within_the_period_returns_the_same_sample():
    cfg = _config()
    hw = SimulatedHardware()
    hw.configure(cfg)
    hw.activate(0.0)
    a = hw.read(0.0).sample.force
    again = hw.read(0.3 * T)
    assert again.periods == 0 and again.sample.force == a


def test_reading_before_activate_is_a_hardware_error():
    hw = SimulatedHardware()
    hw.configure(_config())
    with pytest.raises(HardwareError, match="not active"):
        hw.read(0.0)


def test_the_registry_knows_the_built_ins_and_names_them_for_an_unknown_one():
    assert {"simulated", "topics"} <= set(available())
    assert isinstance(load("simulated"), SimulatedHardware)
    with pytest.raises(HardwareError, match=r"unknown hardware interface 'nope'.*simulated"):
        load("nope")
