"""The topics bridge end to end: the realtime controller with ``hardware:=topics`` and bench_simulator started alone
as its driver (``pacing:=realtime``, ``start_on:=controller``) in another process."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

from hydraulic_loading.bags.reader import open_bag
from hydraulic_loading.runs.launch import die_with_parent, node_command, ros_env, write_overrides
from hydraulic_loading.runs.realtime import run_realtime_node
from hydraulic_loading.scenarios import load_scenario, rig_profile


def test_the_bridge_closes_the_loop_and_the_driver_gets_no_stale_copy_of_a_command(tmp_path):
    """2 ms (the bridge's round trip over DDS is 0.6-1 ms here), 4 s (the 1 s tare, then the approach): the driver
    never receives a command older than the one in force (the shell's monitoring copies of /rig/valve_command once
    reached it every fifth sample, and the plant took a six-sample-old voltage); the run completes with the
    specimen loaded, or a trip says why not."""
    over = {**rig_profile("realistic", "realistic"), "duration": 4.0, "control_period": 0.002}
    cfg, path = load_scenario("constant_force", over)
    logs = tmp_path / "driver"
    logs.mkdir()
    driver: list[subprocess.Popen] = []

    def start_driver(dom: int) -> None:
        cmd = node_command("bench_simulator", Path(path), write_overrides(
            {**over, "pacing": "realtime", "start_on": "controller"}, logs))
        with (logs / "bench.log").open("w") as fh:
            driver.append(subprocess.Popen(cmd, env=ros_env(dom), stdout=fh, stderr=subprocess.STDOUT,
                                           stdin=subprocess.DEVNULL, preexec_fn=die_with_parent))

    try:
        r = run_realtime_node(cfg, path, over, tmp_path / "rt", hardware="topics",
                              on_start=start_driver)
    finally:
        for p in driver:
            p.wait(timeout=30)
    log = (logs / "bench.log").read_text()
    done = re.search(r"run complete: (\d+) steps .* (\d+) stale commands", log)
    assert done, log[-2000:]
    steps, stale = int(done.group(1)), int(done.group(2))
    assert stale == 0, log[-1000:]
    rt = r.extra["realtime"]
    assert rt["hardware"] == "topics", rt
    last = open_bag(Path(r.extra["bag"])).decoded("/rig/load_cell")[-1].wrench.force.x
    if rt["stop_reason"] is None and r.extra["safety_action"] == "none":  # the driver's specimen, loaded
        assert steps == cfg.run.steps and abs(last - 1000.0) < 20.0, (last, rt)
    else:  # on a loaded machine the Python driver's own timer skips samples (docs/performance.md): a defined action
        assert r.extra["trips"], rt
