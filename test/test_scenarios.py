"""Scenario files: valid, ROS-parameter-file shaped, typed so rclpy accepts them."""

import math

import pytest
import yaml

from hydraulic_loading.core.config import PART_TYPES, RigConfig
from hydraulic_loading.core.params import InnerParams, ObserverParams, ParameterError, RunParams, describe
from hydraulic_loading.core.validation.stability import control_period_limit
from hydraulic_loading.paper import CASES
from hydraulic_loading.scenarios import ScenarioError, load_scenario, parameters_of, resolve, scenario_names


def test_paper_cases_ship():
    assert set(CASES) <= set(scenario_names())


@pytest.mark.parametrize("case", CASES)
def test_scenario_values_have_the_declared_types(case):
    """rclpy rejects an integer for a double parameter: every float field is written as a float."""
    flat = parameters_of(resolve(case))
    types = {f"{part}.{row['name']}": type(row["default"]) for part, t in PART_TYPES.items() for row in describe(t)}
    types.update({row["name"]: type(row["default"]) for row in describe(RunParams)})
    for name, value in flat.items():
        if name == "use_sim_time":
            assert value is True
            continue
        assert name in types, f"{case}: unknown parameter {name}"
        if types[name] is float:
            assert isinstance(value, float), f"{case}: {name} = {value!r} must be written as a float"
    doc = yaml.safe_load(resolve(case).read_text())
    assert list(doc) == ["/**"] and "ros__parameters" in doc["/**"]


def test_unknown_and_malformed(tmp_path):
    with pytest.raises(ScenarioError, match="unknown scenario 'nope'"):
        load_scenario("nope")
    bad = tmp_path / "bad.yaml"
    bad.write_text("/**: {ros__parameters: [1, 2")
    with pytest.raises(ScenarioError, match="malformed YAML"):
        load_scenario(str(bad))
    neg = tmp_path / "neg.yaml"
    neg.write_text("/**:\n  ros__parameters:\n    plant:\n      specimen_stiffness: -5.0\n")
    with pytest.raises(ScenarioError, match=r"plant\.specimen_stiffness"):
        load_scenario(str(neg))


def test_control_period_above_the_stability_limit_is_rejected():
    limit = control_period_limit(ObserverParams(), InnerParams())
    assert 0.5e-3 < limit < 0.6e-3
    with pytest.raises(ParameterError, match="stability limit"):
        RigConfig().with_values({"control_period": 0.95 * limit})
    RigConfig().with_values({"control_period": 0.85 * limit})
    # a lower observer bandwidth allows a longer period
    RigConfig().with_values({"observer.bandwidth": 500.0, "control_period": 0.45e-3})
    assert math.isfinite(limit)


def test_a_pre_test_zero_moves_the_programme_and_the_plants_events_with_it():
    from hydraulic_loading.scenarios import pre_test_zero

    base, _ = load_scenario("stiffness_change")
    over = pre_test_zero("stiffness_change", {"duration": 3.0}, 1.5)
    zeroed, _ = load_scenario("stiffness_change", over)
    assert zeroed.spectrum.start_time == 1.5
    assert zeroed.run.duration == 4.5  # --duration stays the programme's
    assert zeroed.plant.stiffness_step_time == base.plant.stiffness_step_time + 1.5
    assert zeroed.plant.stiffness_degradation_start == base.plant.stiffness_degradation_start  # inf stays inf
    assert pre_test_zero("stiffness_change", {"duration": 3.0}, 0.0) == {"duration": 3.0}


@pytest.mark.parametrize("over, seconds, needle", [
    ({"spectrum.start_time": 1.0}, 1.0, "not both"),
    ({}, -1.0, "finite time >= 0"),
    ({}, float("inf"), "finite time >= 0"),
])
def test_a_bad_pre_test_zero_is_refused_with_a_reason(over, seconds, needle):
    from hydraulic_loading.scenarios import pre_test_zero

    with pytest.raises(ScenarioError, match=needle):
        pre_test_zero("constant_force", over, seconds)


def test_a_key_given_twice_in_a_params_file_is_refused_with_both_lines(tmp_path):
    f = tmp_path / "twice.yaml"
    f.write_text("/**:\n  ros__parameters:\n    outer:\n      scheduled:\n        approach_speed: 0.5\n        approach_speed: 0.9\n")
    with pytest.raises(ScenarioError, match=r"twice.yaml:6: outer.scheduled.approach_speed: given twice \(first on line 5\)"):
        load_scenario(str(f))


def test_a_directory_as_scenario_says_it_is_a_directory(tmp_path):
    with pytest.raises(ScenarioError, match="is a directory"):
        load_scenario(str(tmp_path))


def test_a_negative_latency_fault_is_refused():
    with pytest.raises(ParameterError, match=r"fault.magnitude: a latency fault's magnitude \(a delay in s\) must be >= 0"):
        RigConfig().with_values({"fault.kind": "latency", "fault.magnitude": -0.002})


def test_profiles_describe_their_hardware_and_tuning_profiles_the_controllers(tmp_path):
    """A sensor or valve profile sets only sensors.* / valve.*; controller tuning lives in config/tuning."""
    from hydraulic_loading.scenarios import profile, profiles

    for kind in ("sensors", "valve", "tuning"):
        for name in profiles(kind):
            profile(kind, name)  # every shipped profile passes its own check
    bad = tmp_path / "mine.yaml"
    bad.write_text("/**:\n  ros__parameters:\n    sensors:\n      force_noise_std: 1.0\n    inner:\n      k_1: 10.0\n")
    with pytest.raises(ScenarioError, match=r"sets inner\.k_1: controller tuning goes in a tuning profile"):
        profile("sensors", str(bad))
    with pytest.raises(ScenarioError, match=r"sets sensors\.force_noise_std: a tuning profile sets only"):
        profile("tuning", str(bad))


def test_auto_tuning_is_the_one_measured_with_the_profiles_and_none_is_the_paper():
    from hydraulic_loading.scenarios import profile, resolve_tuning, rig_profile

    assert resolve_tuning("realistic", "100hz", None) == ["realistic", "valve-100hz"]
    assert resolve_tuning("realistic", None, ["none"]) == []
    assert resolve_tuning(None, None, ["auto", "paper"]) == ["paper"]
    r1 = rig_profile("realistic", "realistic")
    assert r1["inner.law"] == "classical" and r1["inner.command_filter_bandwidth"] == 600.0
    assert "inner.law" not in rig_profile("realistic", "realistic", ["none"])
    # the paper's settings are the code defaults: its profile changes nothing
    assert RigConfig().with_values(profile("tuning", "paper")) == RigConfig()


def test_every_shipped_hardware_profile_has_its_tuning():
    """The launch file layers config/tuning/<sensors>.yaml and valve-<valve>.yaml for any shipped profile."""
    from hydraulic_loading.scenarios import profiles

    tuning = set(profiles("tuning"))
    assert {*profiles("sensors"), *(f"valve-{v}" for v in profiles("valve"))} <= tuning
