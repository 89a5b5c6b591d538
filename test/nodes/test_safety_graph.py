"""Protection on the node graph: a killed node leads to valve null and a named error; a trip is in the
bag; the reset service clears a latched action and the run goes on."""

from __future__ import annotations

import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from ros.helpers import env_for

from hydraulic_loading.runs.graph import run_on_graph
from hydraulic_loading.runs.launch import GraphError, ros_env, start_graph, supervise
from hydraulic_loading.scenarios import load_scenario


@pytest.mark.parametrize("victim_name", ["position_controller", "rbf_observer", "impedance_controller", "bench_simulator"])
def test_killing_a_node(tmp_path, domain, victim_name):
    """Any single node killed mid-run: the run reports it by name; when a controller dies, the
    simulator (the valve driver) applies valve null and ends by itself; every child is reaped."""
    import rclpy
    from rosgraph_msgs.msg import Clock

    _, path = load_scenario("constant_force")
    params = {"duration": 30.0, "lockstep_timeout": 0.5}
    graph = start_graph(path, params, ros_env(domain), tmp_path, False)
    rclpy.init(args=[])
    node = rclpy.create_node("watch")
    seen: list[int] = []
    node.create_subscription(Clock, "/clock", lambda m: seen.append(m.clock.sec * 10**9 + m.clock.nanosec), 10)
    try:
        deadline = time.monotonic() + 60
        while (not seen or seen[-1] < 0.3e9) and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        assert seen and seen[-1] >= 0.3e9, "the run did not get going"
        victim = next(c for c in graph.children if c.name == victim_name)
        victim.proc.send_signal(signal.SIGKILL)
        sim = next(c for c in graph.children if c.name == "bench_simulator")
        with pytest.raises(GraphError, match=f"{victim_name} exited"):
            supervise(graph, lambda: rclpy.spin_once(node, timeout_sec=0.05), 60.0, "bench_simulator")
        if victim_name != "bench_simulator":
            sim.proc.wait(15)  # the simulator reaches its safe action (valve null) and ends by itself
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        graph.stop()
    if victim_name != "bench_simulator":
        assert sim.proc.returncode == 6
        log = (tmp_path / "bench_simulator.log").read_text()
        assert f"{victim_name} left the graph" in log and "valve null" in log
    assert all(c.proc.poll() is not None for c in graph.children)  # every child reaped


def test_trip_recorded_and_reset(tmp_path):
    """A one-sample spike during the approach trips `hold` (latched); `hydraulic-loading reset` clears
    it and the run goes on to its target; the trip is in the bag."""
    from hydraulic_loading.bags.reader import open_bag

    over = {"duration": 4.0, "fault.kind": "spike", "fault.signal": "force", "fault.start": 0.05,
            "fault.magnitude": 500.0, "safety.implausible_action": "hold"}
    config, path = load_scenario("constant_force", over)
    result: dict[str, subprocess.CompletedProcess] = {}

    def resetter(domain: int) -> None:
        def cli(*argv: str) -> subprocess.CompletedProcess:
            return subprocess.run([sys.executable, "-m", "hydraulic_loading", *argv], env=env_for(domain),
                                  capture_output=True, text=True, timeout=60)

        def work() -> None:  # reset once the trip has latched (not after a fixed wait: the graph's speed varies)
            deadline = time.monotonic() + 60.0
            # a client of the domain cannot clear it nor touch a protection (the operator lock)
            while time.monotonic() < deadline and "ros_reset" not in result:
                got = cli("reset", "--ros", "--timeout", "30")
                if "operator lock" in got.stderr:
                    result["ros_reset"] = got
                    result["ros_set"] = cli("param", "set", "impedance_controller", "safety.contact_force_high",
                                            "2000.0", "--timeout", "30")
                time.sleep(0.2)
            while time.monotonic() < deadline:
                got = subprocess.run([sys.executable, "-m", "hydraulic_loading", "reset"], env=env_for(domain),
                                     capture_output=True, text=True, timeout=60)
                if got.returncode != 0 or "was hold" in got.stdout:
                    result["reset"] = got
                    return
                time.sleep(0.2)
        threading.Thread(target=work, daemon=True).start()

    res = run_on_graph(config, path, over, "lockstep", True, tmp_path, on_start=resetter, record=True)
    assert result["ros_reset"].returncode == 2
    assert "operator lock" in result["ros_set"].stderr, result["ros_set"].stderr
    assert result["reset"].returncode == 0, result["reset"].stderr
    assert "was hold" in result["reset"].stdout
    assert res.series["force"][-1] == pytest.approx(1000.0, rel=0.01)  # resumed after the reset
    contents = open_bag(Path(res.extra["bag"]))
    names = [st.name for msg in contents.decoded("/diagnostics") for st in msg.status]
    assert "safety: implausible force" in names
    assert contents.raw.get("/rig/safety_status")
    # every protection-relevant attempt is in the bag: who asked, and whether it was accepted
    attempts = [{kv.key: kv.value for kv in st.values} for msg in contents.decoded("/diagnostics") for st in msg.status
                if st.name == "operator: impedance_controller"]
    assert {(a["request"], a["accepted"]) for a in attempts} >= {
        ("reset", "false"), ("set safety.contact_force_high", "false"), ("reset", "true")}
    assert any(a["from"].startswith("the operator channel, pid") for a in attempts if a["accepted"] == "true")
    from hydraulic_loading.analysis.analyze import operator_events

    assert [e["request"] for e in operator_events(contents) if e["accepted"]] == ["reset"]


def test_refuses_to_start_on_an_invalid_feedback_signal(domain):
    from ros.helpers import SCENARIOS, node_process, wait_until

    args = ["--params-file", str(SCENARIOS / "constant_force.yaml"), "-p", "wait_for_graph:=false",
            "-p", "fault.kind:=nan_value", "-p", "fault.start:=0.0"]
    with node_process("bench_simulator", domain, args) as proc:
        assert wait_until(lambda: proc.poll() is not None, 20.0)
    out = proc.stdout.read()
    assert proc.returncode == 5 and "refusing to start" in out


STRAY = """
import rclpy
from sensor_msgs.msg import JointState
rclpy.init()
node = rclpy.create_node("bench_simulator", namespace="rig")  # another rig's simulator, by the same name
pub = node.create_publisher(JointState, "/rig/joint_states", 10)
while rclpy.ok():
    rclpy.spin_once(node, timeout_sec=0.1)
"""


def test_another_rig_in_the_domain_ends_the_run_with_a_clear_error(tmp_path):
    """A second publisher of the rig's sensor topic in the run's ROS_DOMAIN_ID (another rig whose lock was
    bypassed, a stray node): its messages would mix with the rig's, so the bench nulls the valve and the run ends
    with an error naming the topic and the publishers."""
    config, path = load_scenario("constant_force", {"duration": 30.0})
    strays: list[subprocess.Popen] = []

    def start_stray(domain: int) -> None:
        strays.append(subprocess.Popen([sys.executable, "-c", STRAY], env=env_for(domain)))

    try:
        t0 = time.monotonic()
        with pytest.raises(GraphError, match=r"another publisher on the rig's topics .* /rig/joint_states"):
            run_on_graph(config, path, {"duration": 30.0}, "lockstep", True, tmp_path, on_start=start_stray)
        assert time.monotonic() - t0 < 25.0  # ended by the check, not at the run's end
    finally:
        for p in strays:
            p.kill()
            p.wait(10)
