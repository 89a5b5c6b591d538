"""One control step in the canonical order (core.loop): reproducible, a stop nulls the valve, an invalid sample
is not given to the controllers."""

import math

import pytest

from hydraulic_loading.core.config import RigConfig
from hydraulic_loading.core.loop import RigLoop


def _config(**values):
    return RigConfig().with_values({"duration": 0.2, **values})


def test_two_loops_with_one_seed_are_identical():
    a = RigLoop(_config(**{"sensors.force_noise_std": 1.0, "plant.seed": 4}))
    b = RigLoop(_config(**{"sensors.force_noise_std": 1.0, "plant.seed": 4}))
    for _ in range(500):
        ra, rb = a.step(), b.step()
        assert ra.sample.force == rb.sample.force and ra.valve.voltage == rb.valve.voltage


def test_sample_times_are_exact_multiples_of_the_period():
    loop = RigLoop(_config())
    for k in range(100):
        assert loop.step().sample.time == pytest.approx(k * 2e-4, abs=1e-15)


def test_a_stop_nulls_the_valve_and_freezes_the_controllers():
    loop = RigLoop(_config())
    for _ in range(100):
        loop.step()
    loop.safety.trip(loop.k * loop.dt, "test", 1.0, 0.0, "stop", 0.0, "a test stop")
    loop.step()  # the supervisor's action reaches the outer loop at the end of this step
    rec = loop.step()
    assert loop.stopped and rec.valve.voltage == 0.0


def test_an_invalid_sample_is_not_given_to_the_controllers():
    """A NaN force sample (an injected fault) is refused: the controllers keep the last valid sample and the
    valve command stays finite."""
    loop = RigLoop(_config(**{"fault.kind": "nan_value", "fault.signal": "force", "fault.start": 0.01,
                              "fault.duration": 0.002}))
    for _ in range(150):
        rec = loop.step()
        assert math.isfinite(rec.valve.voltage)
    assert loop.safety.invalid_samples == 10  # 2 ms at 5 kHz, each counted
