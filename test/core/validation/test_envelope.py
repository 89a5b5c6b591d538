"""The test envelope (core.validation.envelope): in-range settings that would overload the specimen are refused at start, and a
running test's limits only tighten."""

from __future__ import annotations

from dataclasses import replace

import pytest

from hydraulic_loading.core.config import RigConfig
from hydraulic_loading.core.params import ParameterError, SafetyParams
from hydraulic_loading.core.validation.envelope import check_tightening


@pytest.mark.parametrize("values, name, needle", [
    ({"spectrum.level": 1e7}, "spectrum.level", "outside the contact-force limits"),
    ({"spectrum.kind": "sine", "spectrum.level": 2500.0, "spectrum.amplitude": 600.0}, "spectrum.level", "3100"),
    ({"spectrum.kind": "steps", "spectrum.step_times": (0.0, 1.0), "spectrum.step_values": (500.0, 5000.0)},
     "spectrum.step_values", "5000"),
    ({"outer.scheduled.approach_speed": 10.0}, "outer.scheduled.approach_speed", "top speed 1.61 m/s"),
    ({"plant.contact_position": -0.5}, "plant.initial_position", "starts 500 mm into the specimen"),
])
def test_an_in_range_setting_that_overloads_is_refused(values, name, needle):
    with pytest.raises(ParameterError) as info:
        RigConfig().with_values(values)
    assert info.value.name == name and needle in info.value.reason


def test_a_csv_history_beyond_the_limit_is_refused(tmp_path):
    f = tmp_path / "h.csv"
    f.write_text("time,force\n0.0,100.0\n1.0,1e12\n")
    with pytest.raises(ParameterError, match="outside the contact-force limits"):
        RigConfig().with_values({"spectrum.kind": "csv", "spectrum.csv_path": str(f)})


def test_the_programme_within_wider_limits_is_accepted():
    RigConfig().with_values({"spectrum.level": 4000.0, "safety.contact_force_high": 5000.0})


def test_live_limits_only_tighten():
    start = SafetyParams()
    check_tightening(start, replace(start, contact_force_high=2500.0, position_low=-0.02, velocity_action="unload"))
    for change, needle in (({"contact_force_high": 1e7}, "above its 3000"), ({"contact_force_low": -500.0}, "below"),
                           ({"enforce": False}, "cannot be switched off"),
                           ({"contact_force_action": "indicate"}, "milder than unload")):
        with pytest.raises(ParameterError, match=needle):
            check_tightening(start, replace(start, **change))
