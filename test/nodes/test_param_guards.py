"""Parameters the ROS way on the graph (issue 11): start-time and live cross-node guardrails, `param` output
in ros2 param's shape, dump -> load round trip, foreign names in one line."""

from __future__ import annotations

import subprocess
import sys
import time

from ros.helpers import SCENARIOS, env_for, node_process

from hydraulic_loading.scenarios import load_scenario


def test_a_node_started_alone_checks_its_full_configuration(domain):
    """position_controller holds inner.k_* but not the observer: it still refuses a period beyond the limit."""
    with node_process("position_controller", domain, ["--params-file", str(SCENARIOS / "constant_force.yaml"),
                                                      "-p", "control_period:=0.0006"]) as proc:
        out, _ = proc.communicate(timeout=30)
    assert proc.returncode == 2 and "stability limit" in out


def _param(domain: int, *argv: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hydraulic_loading", "param", *argv], env=env_for(domain),
                          capture_output=True, text=True, timeout=60)


def test_live_guardrails_param_output_and_dump_load(tmp_path, domain):
    """On a running graph (a long lockstep run, stopped once the commands are done)."""
    from hydraulic_loading.runs.launch import ros_env, start_graph

    _, path = load_scenario("constant_force", {"duration": 100.0})
    graph = start_graph(path, {"duration": 100.0, "use_sim_time": True}, ros_env(domain), tmp_path, True)
    dump = tmp_path / "pc.yaml"
    try:
        got = {key: _param(domain, *argv) for key, argv in (
            ("bandwidth", ("set", "rbf_observer", "observer.bandwidth", "50000.0")),
            ("k1", ("set", "position_controller", "inner.k_1", "100000.0")),
            ("valve", ("set", "bench_simulator", "valve.natural_frequency", "150.0")),
            ("law", ("set", "position_controller", "inner.law", "classical")),
            ("switch", ("set", "position_controller", "inner.valve_natural_frequency", "150.0")),
            ("integral", ("set", "impedance_controller", "outer.scheduled.integral_bandwidth", "400.0")),
            ("impedance", ("set", "impedance_controller", "outer.scheduled.bandwidth", "400.0")),
            ("filter", ("set", "position_controller", "inner.command_filter_bandwidth", "200.0")),
            ("get", ("get", "position_controller", "inner.k_1")),
            ("foreign", ("get", "position_controller", "plant.specimen_stiffness")),
            ("describe", ("describe", "position_controller", "inner.k_3")),
            ("list", ("list",)),
            ("dump", ("dump", "position_controller", str(dump))),
            ("load", ("load", "position_controller", str(dump))),
            ("alive", ("get", "bench_simulator", "duration")),
        )}
    finally:
        asked = time.monotonic()
        graph.stop()
    # SIGINT ends the composed lockstep run at once (its executor ran the cascade of steps to the run's end: 96 s),
    # and its exit code says it ended early
    assert time.monotonic() - asked < 10.0 and graph.exit_codes == {"composed": 3}, graph.exit_codes
    assert "the run ended early at step" in (tmp_path / "composed.log").read_text()
    # refused with the reason on stderr and exit code 0, as `ros2 param set` does; the run goes on
    for key in ("bandwidth", "k1"):
        err = got[key].stderr
        assert got[key].returncode == 0 and "Setting parameter failed" in err and "stability limit" in err, err
    # the bench's valve slower than the running backstepping law tolerates: refused by the bench with the reason
    assert got["valve"].returncode == 0 and "limit-cycles" in got["valve"].stderr, got["valve"].stderr
    # the force integral against the position command's bandwidth (core.validation.stability), from either side: the
    # impedance controller checks against the position controller's filter and the other way round; the integral
    # runs at most at the impedance bandwidth (150 rad/s), so 400 alone is accepted and the impedance's 400 not
    assert got["integral"].returncode == 0, got["integral"].stderr
    for key in ("impedance", "filter"):
        assert got[key].returncode == 0 and "limit-cycles" in got[key].stderr, got[key].stderr
    assert "326 rad/s" in got["impedance"].stderr and "87 rad/s" in got["filter"].stderr
    for key in ("law", "switch"):  # the position law is chosen once, at start
        assert got[key].returncode == 0 and "at start" in got[key].stderr, got[key].stderr
    assert got["get"].stdout.strip() == "Double value is: 1000.0"  # unchanged
    assert got["foreign"].returncode == 2 and got["foreign"].stderr.count("\n") == 1
    assert "Traceback" not in got["foreign"].stderr
    d = got["describe"].stdout
    assert d.startswith("Parameter name: inner.k_3\n  Type: double\n  Description:") and "Min value: 1.0" in d
    listed = got["list"].stdout
    assert "/rig/position_controller:\n  control_period\n" in listed and "\n  inner.k_1\n" in listed
    assert got["dump"].returncode == 0 and dump.read_text().startswith("/rig/position_controller:\n  ros__parameters:")
    assert got["load"].returncode == 0, got["load"].stdout + got["load"].stderr
    assert "Set parameter inner.k_1 successful" in got["load"].stdout
    assert got["alive"].stdout.strip() == "Double value is: 100.0"  # the graph was still running


def test_sigint_mid_run_leaves_no_fatal_or_traceback(tmp_path, domain):
    """SIGINT to every node of a running graph (separate processes), three times: clean logs; the simulator's exit
    code says the run ended early."""
    from hydraulic_loading.runs.launch import ros_env, start_graph

    _, path = load_scenario("constant_force", {"duration": 100.0})
    for rep in range(3):
        logs = tmp_path / f"r{rep}"
        logs.mkdir()
        graph = start_graph(path, {"duration": 100.0, "use_sim_time": True}, ros_env(domain), logs, False)
        try:
            assert _param(domain, "get", "bench_simulator", "duration").returncode == 0  # it is up and running
        finally:
            graph.stop()
        for c in graph.children:
            text = c.log.read_text()
            assert "FATAL" not in text and "Traceback" not in text, (c.name, text[-2000:])
            # the simulator says a run it had started ended early (3, and a line in its log); the other nodes, and a
            # simulator stopped before its graph was complete, end cleanly
            want = 3 if c.name == "bench_simulator" and "graph complete: starting" in text else 0
            assert graph.exit_codes[c.name] == want, (c.name, graph.exit_codes, text[-1000:])
            if want:
                assert "the run ended early at step" in text


FORGER = """
import time
import rclpy
from rcl_interfaces.msg import Parameter, ParameterEvent, ParameterType, ParameterValue
rclpy.init()
node = rclpy.create_node("forger")
pub = node.create_publisher(ParameterEvent, "/parameter_events", 10)
time.sleep(1.0)  # discovery
event = ParameterEvent(node="/rig/impedance_controller", changed_parameters=[Parameter(
    name="outer.scheduled.integral_bandwidth",
    value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=1.0))])
for _ in range(10):
    pub.publish(event)
    time.sleep(0.1)
time.sleep(1.0)
"""


def test_a_forged_parameter_event_does_not_open_the_guard(tmp_path, domain):
    """A /parameter_events message claiming the force integral's bandwidth is 1 rad/s (it is 100): the position
    controller asks the impedance controller itself, so a command filter that limit-cycles the force loop at the real
    integral stays refused (the event alone let it through), and the forged claim is logged."""
    from hydraulic_loading.runs.launch import ros_env, start_graph

    _, path = load_scenario("constant_force", {"duration": 100.0})
    graph = start_graph(path, {"duration": 100.0, "use_sim_time": True}, ros_env(domain), tmp_path, False)
    try:
        assert _param(domain, "get", "position_controller", "inner.command_filter_bandwidth").returncode == 0
        forged = subprocess.run([sys.executable, "-c", FORGER], env=env_for(domain), capture_output=True, text=True,
                                timeout=60)
        assert forged.returncode == 0, forged.stderr
        time.sleep(1.0)
        got = _param(domain, "set", "position_controller", "inner.command_filter_bandwidth", "100.0")
    finally:
        graph.stop()
    assert "Setting parameter failed" in got.stderr and "limit-cycles" in got.stderr, got.stderr
    log = (tmp_path / "position_controller.log").read_text()
    assert "/parameter_events said /rig/impedance_controller set outer.scheduled.integral_bandwidth = 1.0" in log
