"""One typing of parameter values, rcl's (issue 11): a scenario file, --set and param set agree."""

import math

import pytest

from hydraulic_loading.cli import main
from hydraulic_loading.paramtypes import ros_literal, value_of
from hydraulic_loading.ros.param_tool import parse_value
from hydraulic_loading.scenarios import ScenarioError, load_scenario

# text -> (type rcl gives it, accepted for outer.variable.range (DOUBLE))
TABLE = [("2e3", float, True), ("1e5", float, True), ("2000", int, False), ("2000.0", float, True),
         (".nan", float, False), ("true", bool, False), ("[1.0, 2.0]", list, False), (".inf", float, False)]


def _file(tmp_path, text):
    f = tmp_path / "s.yaml"
    f.write_text(f"/**:\n  ros__parameters:\n    duration: 0.01\n    outer:\n      variable:\n        range: {text}\n")
    return f


@pytest.mark.parametrize("text, kind, accepted", TABLE)
def test_every_entry_point_types_and_checks_alike(tmp_path, capsys, text, kind, accepted):
    assert type(value_of(text, "x")) is kind and type(parse_value(text)) is kind
    try:
        config, _ = load_scenario(str(_file(tmp_path, text)))
        from_file = config.outer.variable.range
    except ScenarioError as exc:
        from_file = None
        assert ":6: outer.variable.range" in str(exc)  # the file and the line of the bad value
    code = main(["simulate", "constant_force", "--duration", "0.01", "--set", f"outer.variable.range={text}", "--json"])
    err = capsys.readouterr().err
    assert (from_file is not None) == accepted == (code == 0)
    if not accepted:
        assert "--set outer.variable.range" in err and err.count("\n") == 1
    if kind is int:
        assert "write 2000.0" in err  # the decimal-point hint rclpy's refusal needs
    if accepted:
        assert from_file == pytest.approx(float(text))


def test_literals_round_trip_through_the_typing():
    for v in (2000.0, 1e-4, -0.05, math.inf, 3, True, "scheduled", [1.0, 2.5], ["ramp", "dwell"], "2e3"):
        back = value_of(ros_literal(v), "x")
        assert back == v and type(back) is type(v), (v, ros_literal(v), back)
