"""Recording: loss-free counts, two readers agree, manifest, parameter events, SIGKILL + recover."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from ros.helpers import env_for, wait_until

from hydraulic_loading.bags.reader import bag_series, open_bag
from hydraulic_loading.contract import SERIES_TOPICS
from hydraulic_loading.runs.graph import run_on_graph
from hydraulic_loading.scenarios import load_scenario

OVER = {"duration": 0.4, "outer.damping_mode": "variable", "safety.enforce": False}


@pytest.fixture(scope="module", params=[False, True], ids=["separate", "composed"])
def recorded(tmp_path_factory, request):
    """One recorded lockstep run: the recorder a process of its own, or composed with the rig (in-process)."""
    out = tmp_path_factory.mktemp("rec")
    config, path = load_scenario("constant_force", OVER)
    res = run_on_graph(config, path, OVER, "lockstep", request.param, out, record=True)
    return res, Path(res.extra["bag"]), {}


@pytest.fixture(scope="module")
def recorded_with_change(tmp_path_factory):
    """A recorded lockstep run (composed: a 3 s run takes seconds, separate ones a minute) with a live parameter
    change in the middle."""
    out = tmp_path_factory.mktemp("rec_change")
    # 3 s of bench time: on a busy machine the `param set` process takes seconds to start, and it must land while
    # the run (and its recorder) is still going
    over = {**OVER, "duration": 3.0}
    config, path = load_scenario("constant_force", over)
    done: dict[str, subprocess.CompletedProcess] = {}

    def tuner(domain: int) -> None:
        def work() -> None:  # once the run has started (every subscriber matched, the recorder's too)
            log = out / "logs" / "composed.log"
            wait_until(lambda: log.exists() and "graph complete: starting" in log.read_text(), 120.0)
            time.sleep(0.3)
            done["set"] = subprocess.run(
                [sys.executable, "-m", "hydraulic_loading", "param", "set", "impedance_controller",
                 "outer.variable.range", "150000.0"], env=env_for(domain), capture_output=True, text=True, timeout=60)
        threading.Thread(target=work, daemon=True).start()

    res = run_on_graph(config, path, over, "lockstep", True, out, on_start=tuner, record=True)
    return res, Path(res.extra["bag"]), done


def test_every_published_message_is_recorded(recorded):
    _, bag, _ = recorded
    contents = open_bag(bag)
    n = round(OVER["duration"] / 2e-4)
    diag = {}
    for msg in contents.decoded("/diagnostics"):
        for st in msg.status:
            diag = {kv.key: kv.value for kv in st.values}
    resends = int(diag["resends"])
    for t in SERIES_TOPICS:
        published = n + resends if t in ("/rig/joint_states", "/rig/load_cell", "/rig/pressure_a", "/rig/pressure_b",
                                          "/rig/ground_truth") else n
        assert len(contents.raw[t]) == published, t
    # /clock at the simulator's clock_publish_frequency (1 kHz: every 5th sample of 0.2 ms), a resend no new tick
    assert len(contents.raw["/clock"]) == len({k * 200_000 // 1_000_000 for k in range(n)}) == n // 5
    assert (bag / "metadata.yaml").is_file()


def test_rosbags_and_mcap_ros2_read_the_same_values(recorded):
    from mcap_ros2.reader import read_ros2_messages

    _, bag, _ = recorded
    contents = open_bag(bag)
    via_rosbags = [m.wrench.force.x for m in contents.decoded("/rig/load_cell")]
    mcap_file = next(bag.glob("*.mcap"))
    via_mcap = [m.ros_msg.wrench.force.x for m in read_ros2_messages(str(mcap_file), topics=["/rig/load_cell"])]
    assert len(via_rosbags) > 100 and via_rosbags == via_mcap
    est_rosbags = [list(m.position) for m in contents.decoded("/rig/state_estimate")]
    est_mcap = [list(m.ros_msg.position) for m in read_ros2_messages(str(mcap_file), topics=["/rig/state_estimate"])]
    assert est_rosbags == est_mcap
    # REP 105 frames (msg_defs/contract.yaml, links of config/rig.urdf), as recorded from the graph
    frames = {name: {m.ros_msg.header.frame_id for m in read_ros2_messages(str(mcap_file), topics=[name])}
              for name in ("/rig/load_cell", "/rig/pressure_a", "/rig/joint_states", "/rig/force_reference")}
    assert frames == {"/rig/load_cell": {"load_cell"}, "/rig/pressure_a": {"cylinder"},
                      "/rig/joint_states": {"rig_base"}, "/rig/force_reference": {"load_cell"}}


def test_manifest_is_complete(recorded):
    _, bag, _ = recorded
    m = open_bag(bag).manifest
    for key in ("scenario", "source", "pacing", "seed", "version", "git_revision", "host", "parameters"):
        assert key in m, key
    assert m["scenario"] == "constant_force" and m["pacing"] == "lockstep" and m["source"] == "node_graph"
    assert set(m["parameters"]) == {"bench_simulator", "impedance_controller", "rbf_observer", "position_controller"}
    assert m["parameters"]["impedance_controller"]["outer.damping_mode"] == "variable"
    assert m["parameters"]["position_controller"]["inner.k_3"] == 1500.0
    assert m["nodes_not_answering"] == []


def test_parameter_change_is_recorded_with_its_time(recorded_with_change):
    from hydraulic_loading.analysis.analyze import analyze_bag

    _, bag, done = recorded_with_change
    assert done["set"].returncode == 0, done["set"].stderr
    changes = analyze_bag(bag)["summary"]["parameter_changes"]
    hit = [c for c in changes if c["name"] == "outer.variable.range"]
    assert hit and hit[0]["value"] == 150000.0 and hit[0]["node"].endswith("impedance_controller")
    # a sim-time stamp inside the run (0 when the change landed before sample 0: the run waits for the graph)
    assert 0.0 <= hit[0]["time_s"] <= 3.0


def _kill_at_1_5_s(graph, victim: str) -> tuple[float, list[tuple[float, int]]]:
    """Watch /clock until sim time 1.5 s, then SIGKILL the child ``victim``; (wall time of the kill, the /clock
    seen as (wall, sim ns))."""
    import rclpy
    from rosgraph_msgs.msg import Clock

    rclpy.init(args=[])
    node = rclpy.create_node("clock_watch")
    seen: list[tuple[float, int]] = []
    node.create_subscription(Clock, "/clock", lambda m: seen.append((time.monotonic(), m.clock.sec * 10**9 + m.clock.nanosec)), 10)
    try:
        deadline = time.monotonic() + 60
        while (not seen or seen[-1][1] < 1.5e9) and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        assert seen and seen[-1][1] >= 1.5e9, "the run did not get going"
        child = next(c for c in graph.children if c.name == victim)
        t_kill = time.monotonic()
        child.proc.send_signal(signal.SIGKILL)
        child.proc.wait(10)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        graph.stop()
    assert child.proc.returncode == -signal.SIGKILL
    return t_kill, seen


def _sim_time_before(seen: list[tuple[float, int]], wall: float) -> int:
    before = [ns for w, ns in seen if w <= wall]
    return before[-1] if before else 0


KILL_RUN = {"duration": 20.0, "extra_subscribers": 1, "recorder_window": 2000}


def test_sigkill_then_recover(tmp_path, domain):
    """Kill the recorder mid-run: `bag recover` gives a bag with everything up to <= 0.5 s before the kill."""
    from hydraulic_loading.runs.launch import ros_env, start_graph

    config, path = load_scenario("constant_force", {"duration": 20.0})
    bag = tmp_path / "bag"
    rec = ("bag_recorder", [sys.executable, "-m", "hydraulic_loading.nodes.bag_recorder", "--ros-args", "-p", f"bag_path:={bag}"])
    graph = start_graph(path, KILL_RUN, ros_env(domain), tmp_path, True, [rec])
    t_kill, seen = _kill_at_1_5_s(graph, "bag_recorder")
    assert not (bag / "metadata.yaml").exists()
    required_ns = _sim_time_before(seen, t_kill - 0.5)  # sim time that was current 0.5 s (wall) before the kill
    proc = subprocess.run([sys.executable, "-m", "hydraulic_loading", "bag", "recover", str(bag), "--json"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    info = json.loads(proc.stdout)
    assert info["truncated"] is True
    contents = open_bag(bag)
    series, _ = bag_series(contents, config.run.control_period)
    assert series["time"][-1] * 1e9 >= required_ns - 1
    # and analyze works on the part that survived and says so
    out = subprocess.run([sys.executable, "-m", "hydraulic_loading", "analyze", str(bag), "--out", str(tmp_path / "rep")],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "of the planned 20 s" in out.stdout


def test_sigkill_of_the_composed_rig_leaves_a_finished_journal(tmp_path, domain):
    """Kill the composed rig (its recorder inside, the journal written by a child process) mid-run: the child sees
    the pipe close and finishes the journal (MCAP footer) with everything it got, up to a batch before the kill;
    `bag recover` makes the bag."""
    from hydraulic_loading.bags.journal import JOURNAL_NAME
    from hydraulic_loading.runs.launch import ros_env, start_graph

    config, path = load_scenario("constant_force", {"duration": 20.0})
    bag = tmp_path / "bag"
    graph = start_graph(path, KILL_RUN, ros_env(domain), tmp_path, True, record_to=bag)
    t_kill, seen = _kill_at_1_5_s(graph, "composed")
    journal = bag / JOURNAL_NAME
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and not journal.read_bytes().endswith(b"\x89MCAP0\r\n"):
        time.sleep(0.1)
    assert journal.read_bytes().endswith(b"\x89MCAP0\r\n"), "the writer did not finish the journal"
    proc = subprocess.run([sys.executable, "-m", "hydraulic_loading", "bag", "recover", str(bag), "--json"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    series, _ = bag_series(open_bag(bag), config.run.control_period)
    assert series["time"][-1] * 1e9 >= _sim_time_before(seen, t_kill - 0.5) - 1


def test_offline_and_graph_bags_give_the_same_metrics(recorded, tmp_path):
    from hydraulic_loading.analysis.analyze import analyze_bag
    from hydraulic_loading.bags.offline_bag import write_run
    from hydraulic_loading.runs.offline import simulate

    _, graph_bag, _ = recorded
    config, _ = load_scenario("constant_force", OVER)
    off_bag = write_run(simulate(config), tmp_path / "offline")
    a, b = analyze_bag(off_bag)["summary"], analyze_bag(graph_bag)["summary"]
    for key, value in a["headline"].items():
        other = b["headline"][key]
        if value is None:
            assert other is None, key
        else:
            assert other == pytest.approx(value, abs=1e-6, rel=1e-6), key
    # and the messages themselves: the valve command's every named value (U, P_L included) as the graph sent it
    import numpy as np

    off, graph = (np.array([list(m.position) for m in open_bag(x).decoded("/rig/valve_command")])
                  for x in (off_bag, graph_bag))
    assert off.shape == graph.shape and np.allclose(off, graph, rtol=1e-9, atol=1e-9)
    # the same topics at the same rates: /clock at the simulator's 1 kHz, the latched safety status, /diagnostics
    from rosbags.rosbag2 import Reader

    def counts(bag: Path) -> dict[str, int]:
        with Reader(bag) as r:
            return {c.topic: c.msgcount for c in r.connections if c.topic not in ("/rosout", "/parameter_events")}

    co, cg = counts(off_bag), counts(graph_bag)
    assert set(co) == set(cg), set(co) ^ set(cg)
    assert {t: n for t, n in co.items() if t != "/diagnostics"} == {t: n for t, n in cg.items() if t != "/diagnostics"}
    assert co["/diagnostics"] >= 1 and cg["/diagnostics"] >= 1  # once a second: of sim time offline, of wall time live


def _log_times(bag: Path) -> dict[str, list[int]]:
    from mcap.reader import make_reader

    out: dict[str, list[int]] = {}
    with open(next(bag.glob("*.mcap")), "rb") as fh:
        reader = make_reader(fh)
        for _, channel, message in reader.iter_messages():
            out.setdefault(channel.topic, []).append(message.log_time)
    return out


def test_one_timeline_per_bag(recorded):
    """Every message is logged on the run's sim clock (no wall-time /rosout), stamps from the message header
    where the type has one, else the newest /clock: all inside [0, duration]."""
    _, bag, _ = recorded
    times = _log_times(bag)
    end = int(OVER["duration"] * 1e9)
    for name, ts in times.items():
        assert 0 <= min(ts) and max(ts) <= end, (name, min(ts), max(ts))
    assert "/rosout" in times  # the nodes log at start: wall-stamped messages, on the sim timeline here
    period = int(2e-4 * 1e9)
    assert all(t % period == 0 for t in times["/rig/safety_status"])  # a sample time, not bytes of the message


def test_each_topic_once_and_metadata_for_jazzy(recorded):
    import yaml

    _, bag, _ = recorded
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["ros_distro"] == "jazzy"
    topics = [t["topic_metadata"]["name"] for t in meta["topics_with_message_count"]]
    assert len(topics) == len(set(topics))  # /diagnostics once
    assert all(t["message_count"] > 0 for t in meta["topics_with_message_count"])  # no empty connection
    qos = {t["topic_metadata"]["name"]: t["topic_metadata"]["offered_qos_profiles"]
           for t in meta["topics_with_message_count"]}
    durability = qos["/rig/safety_status"][0]["durability"]
    assert durability in (1, "transient_local")  # the latched topic replays latched
    contents = open_bag(bag)
    trips = [st for msg in contents.decoded("/diagnostics") for st in msg.status if st.name.startswith("safety: ")]
    latched = {kv.key: kv.value for kv in contents.decoded("/rig/safety_status")[-1].values}
    assert len(trips) == int(latched["trips"]) >= 1  # each trip once (it was two to four times)


def test_recording_is_loss_free_from_sample_0_under_load(tmp_path):
    """Two recorded runs at once with a CPU hog beside them, four times: every topic, /clock included, has
    every sample from 0 (published == recorded); bench/lossfree.py runs 50 composed and 20 separate beside two."""
    hog = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        for rep in range(4):
            procs = []
            for j in range(2):
                out = tmp_path / f"r{rep}_{j}"
                procs.append((out, subprocess.Popen(
                    [sys.executable, "-m", "hydraulic_loading", "run", "constant_force", "--duration", "0.1",
                     "--out", str(out), "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)))
            for out, p in procs:
                _, stderr = p.communicate(timeout=240)
                assert p.returncode == 0, stderr[-2000:]
                contents = open_bag(out / "bag")
                diag = {}
                for msg in contents.decoded("/diagnostics"):
                    for st in msg.status:
                        if st.hardware_id == "bench_simulator":
                            diag = {kv.key: kv.value for kv in st.values}
                resends = int(diag["resends"])
                n = 500
                for t in SERIES_TOPICS:
                    stamps = sorted({TYPESTORE_STAMP(m) for m in contents.decoded(t)})
                    assert len(stamps) == n and stamps[0] == 0, (rep, t, len(stamps), stamps[:3])
                clock = contents.decoded("/clock")
                # /clock at 1 kHz of sim time (every 5th sample), from t = 0; a resend is no new tick
                ticks = [m.clock.sec * 10**9 + m.clock.nanosec for m in clock]
                assert ticks == [k * 1_000_000 for k in range(n // 5)], (rep, resends, ticks[:3])
    finally:
        hog.kill()
        hog.wait()


def TYPESTORE_STAMP(msg) -> int:
    return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec


def test_bag_params_reproduces_the_run(recorded, tmp_path):
    """`bag params` of a lockstep graph bag without live changes -> `simulate FILE` gives its force series."""
    import numpy as np

    from hydraulic_loading.runs.offline import simulate

    _, bag, _ = recorded
    params = tmp_path / "run.yaml"
    p = subprocess.run([sys.executable, "-m", "hydraulic_loading", "bag", "params", str(bag), "-o", str(params)],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    assert "no live parameter change" in params.read_text()
    config, _ = load_scenario(str(params))
    series, _ = bag_series(open_bag(bag), config.run.control_period)
    again = simulate(config).series
    assert np.max(np.abs(again["force"] - series["force"])) <= 1e-6
