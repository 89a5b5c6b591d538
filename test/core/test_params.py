"""Parameter sets (core.params, core.schema): typed values, ranges, cross-field checks, flat names."""

import math

import pytest

from hydraulic_loading.core.config import PART_TYPES, RigConfig
from hydraulic_loading.core.params import InnerParams, ParameterError, RunParams, coerce, describe
from hydraulic_loading.core.schema import param


def test_every_field_has_a_description_and_numbers_a_range():
    for part, cls in PART_TYPES.items():
        for row in describe(cls):
            assert row["description"], f"{part}.{row['name']}"
            if isinstance(row["default"], float):
                assert row["low"] is not None and row["high"] is not None, f"{part}.{row['name']}"


def test_flat_names_round_trip():
    cfg = RigConfig().with_values({"outer.damping_mode": "fixed", "duration": 2.0, "valve.natural_frequency": 300.0})
    flat = cfg.flat()
    assert flat["outer.damping_mode"] == "fixed" and flat["duration"] == 2.0 and flat["valve.natural_frequency"] == 300.0
    assert RigConfig().with_values(flat) == cfg


@pytest.mark.parametrize("values, needle", [
    ({"inner.k_1": 1000}, "write 1000.0"),  # an INTEGER for a DOUBLE, as rclpy refuses it
    ({"inner.k_1": -1.0}, "outside"),
    ({"inner.k_1": math.nan}, "NaN"),
    ({"outer.damping_mode": "fast"}, "not one of"),
    ({"nosuch.value": 1.0}, "unknown part"),
    ({"inner.nosuch": 1.0}, "unknown parameter"),
])
def test_bad_values_are_refused_with_the_reason(values, needle):
    with pytest.raises(ParameterError, match=needle):
        RigConfig().with_values(values)


def test_cross_field_check_and_coerce_leave_the_original_alone():
    base = InnerParams()
    with pytest.raises(ParameterError, match="widen the bounds"):
        coerce(base, {"beta_1_initial": 1e7})
    assert base == InnerParams()
    assert coerce(base, {"k_3": 2000.0}).k_3 == 2000.0


def test_param_helper_carries_metadata_and_copies_list_defaults():
    from dataclasses import dataclass, field, fields

    @dataclass
    class Part:
        level: float = param(1.0, "a level", "N", 0.0, 10.0)
        items: tuple = param((1.0, 2.0), "a list")
        other: int = field(default=0)

    meta = {f.name: f.metadata for f in fields(Part)}
    assert meta["level"]["unit"] == "N" and meta["level"]["high"] == 10.0
    assert Part().items == (1.0, 2.0) and Part().items is not Part.__dataclass_fields__["items"]


def test_a_renamed_parameter_is_refused_with_its_new_name():
    with pytest.raises(ParameterError, match=r"inner\.feedforward_lead: renamed to inner\.classical\.feedforward_extra_lead"):
        RigConfig().with_values({"inner.feedforward_lead": 1e-4})


def test_an_unknown_name_suggests_the_near_ones_not_a_class_name():
    with pytest.raises(ParameterError, match=r"unknown parameter \(did you mean outer\.scheduled\.approach_speed") as exc:
        RigConfig().with_values({"outer.aproach_speed": 0.5})
    assert "OuterParams" not in str(exc.value)


def test_every_description_is_one_line_a_person_can_read():
    """A description says what the parameter is and its unit in at most 120 characters (`param describe`
    prints it verbatim); the longer explanations are in docs/parameters.md."""
    from hydraulic_loading.nodes.bag_recorder import RecorderParams
    from hydraulic_loading.nodes.bench_simulator import SimulatorParams
    from hydraulic_loading.realtime.loop import LoopParams, ShellParams
    from hydraulic_loading.ros.node import NodeParams

    long = [f"{cls.__name__}.{row['name']} ({len(row['description'])})"
            for cls in [RunParams, *PART_TYPES.values(), LoopParams, ShellParams, NodeParams, SimulatorParams,
                        RecorderParams]
            for row in describe(cls) if len(row["description"]) > 120 or "\n" in row["description"]]
    assert not long


def test_the_parameters_a_test_needs_are_few_and_exist():
    from hydraulic_loading.docs import ESSENTIAL

    names = set(RigConfig().flat())
    assert len(ESSENTIAL) <= 15 and set(ESSENTIAL) <= names


def test_the_force_loops_parameters_are_grouped_and_the_old_names_refused_with_the_new():
    from hydraulic_loading.core.params import RENAMED

    cfg = RigConfig().with_values({"outer.scheduled.bandwidth": 30.0, "outer.hold.tracking_bandwidth": 20.0})
    assert cfg.outer.scheduled.bandwidth == 30.0 and cfg.outer.hold.tracking_bandwidth == 20.0
    assert cfg.flat()["outer.scheduled.bandwidth"] == 30.0 and "outer.scheduled" not in cfg.flat()
    for old, (new, _) in RENAMED.items():
        assert new in cfg.flat(), new
        with pytest.raises(ParameterError, match=f"renamed to {new}"):
            RigConfig().with_values({old: RigConfig().flat()[new]})
