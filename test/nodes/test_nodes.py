"""Each node alone: starts with a scenario file, exposes and validates its parameters, exits on SIGINT."""

from __future__ import annotations

import pytest
from ros.helpers import SCENARIOS, node_process, wait_until

from hydraulic_loading.ros.param_tool import ParamClient

NODES = {
    # node: (a parameter it has, an invalid value and what the reason says, a valid value)
    "bench_simulator": ("plant.specimen_stiffness", -1.0, "out of range", 1.2e5),
    "rbf_observer": ("observer.bandwidth", 0.0, "out of range", 900.0),
    "position_controller": ("inner.k_1", -5.0, "out of range", 1200.0),
    "impedance_controller": ("outer.damping_mode", "soft", "not one of", "variable"),
}


@pytest.mark.parametrize("node", sorted(NODES))
def test_node_alone(node, domain):
    name, bad, reason, good = NODES[node]
    args = ["--params-file", str(SCENARIOS / "step_spectrum.yaml")]
    with node_process(node, domain, args) as proc:
        client = ParamClient(node, timeout=15.0)
        try:
            names = client.list()
            assert name in names and "control_period" in names and "pacing" in names
            assert client.get(["spectrum.step_values"] if node == "impedance_controller" else ["control_period"])
            d = client.describe([name])[0]
            assert d.description
            if isinstance(bad, float):
                assert d.floating_point_range, "numeric parameters carry their range"
            before = client.get([name])[name]
            ok, why = client.set(name, bad)
            assert not ok and reason in why
            assert client.get([name])[name] == before  # nothing changed
            ok, why = client.set(name, good)
            assert ok, why
            assert client.get([name])[name] == good
            ok, why = client.set("control_period", 1e-4)
            assert not ok and "only be set at start" in why
            if node == "impedance_controller":  # a pre-test zero cannot be moved under a running programme
                ok, why = client.set("spectrum.start_time", 2.0)
                assert not ok and "only be set at start" in why
        finally:
            client.close()
        assert proc.poll() is None, "the node must keep running"
    out = proc.stdout.read()
    assert proc.returncode == 0, out
    assert "Traceback" not in out


def test_scenario_values_reach_the_node(domain):
    with node_process("impedance_controller", domain, ["--params-file", str(SCENARIOS / "step_spectrum.yaml")]):
        client = ParamClient("impedance_controller", timeout=15.0)
        try:
            got = client.get(["spectrum.kind", "spectrum.step_values", "scenario"])
        finally:
            client.close()
    assert got["spectrum.kind"] == "steps"
    assert list(got["spectrum.step_values"]) == [500.0, 1000.0, 1500.0, 1000.0]
    assert got["scenario"] == "step_spectrum"


def test_invalid_startup_value_is_refused_with_a_reason(domain):
    with node_process("position_controller", domain, ["-p", "inner.k_1:=-3.0"]) as proc:
        assert wait_until(lambda: proc.poll() is not None, 15.0)
    out = proc.stdout.read()
    assert proc.returncode == 2
    assert "inner.k_1" in out and "Traceback" not in out


def test_integer_for_a_double_gets_a_hint(domain):
    with node_process("rbf_observer", domain, ["-p", "observer.bandwidth:=900"]) as proc:
        assert wait_until(lambda: proc.poll() is not None, 15.0)
    out = proc.stdout.read()
    assert proc.returncode == 2 and "decimal point" in out
