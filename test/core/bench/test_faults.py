"""Fault injection (core.bench.faults): each sensor fault does what it says in its window, and nothing outside it."""

import math
from dataclasses import dataclass

import pytest

from hydraulic_loading.core.bench.faults import SensorFaults
from hydraulic_loading.core.params import FaultParams


@dataclass(frozen=True)
class Sample:
    position: float = 0.1
    force: float = 500.0
    pressure_a: float = 6e6
    pressure_b: float = 4e6


@pytest.mark.parametrize("kind, check", [
    ("dropout", lambda s: s is None),
    ("nan_value", lambda s: math.isnan(s.force) and s.position == 0.1),
    ("spike", lambda s: s.force == 600.0),
])
def test_sensor_fault_in_its_window_only(kind, check):
    f = SensorFaults(FaultParams(kind=kind, signal="force", start=1.0, duration=0.5, magnitude=100.0))
    assert f.apply(0.5, Sample()) == Sample()
    assert check(f.apply(1.2, Sample()))
    assert f.apply(1.6, Sample()) == Sample()


def test_stuck_holds_the_first_value_and_latency_delays():
    stuck = SensorFaults(FaultParams(kind="stuck", signal="position", start=0.0))
    assert stuck.apply(0.0, Sample(position=0.1)).position == 0.1
    assert stuck.apply(0.1, Sample(position=0.2)).position == 0.1
    lat = SensorFaults(FaultParams(kind="latency", signal="all", start=0.0, magnitude=0.002))
    outs = [lat.apply(k * 2e-4, Sample(position=k * 1.0)) for k in range(20)]
    assert outs[9] is None or outs[9].position <= 0.0  # nothing newer than 2 ms old
    assert outs[19].position == pytest.approx(9.0)  # 10 samples (2 ms) late
