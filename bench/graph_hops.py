"""Where a lockstep step of the separate-process graph goes: per-hop costs on the critical path (issue 15).

Runs the four nodes as `run` starts them (one process each, nothing outside the graph) with a tracer injected
into every process (a ``sitecustomize`` on PYTHONPATH: no change to the package). The tracer records, with the
machine-wide monotonic clock, when each contract message is published (entry and return of ``publish``) and when
each subscription callback starts, with the sample index of the message's stamp. From those it rebuilds every
step k of the critical path

    valve_command k-1 reaches the simulator -> physics -> joint_states k published ... load_cell k published
    -> load_cell k reaches impedance_controller -> position_command k published
    -> position_command k reaches position_controller (its last input) -> valve_command k published
    -> valve_command k reaches the simulator

and prints the median and 90th percentile of each segment, what they add up to, and the measured step time.
It also counts the deliveries per step (callbacks run, by topic). Not a test; run on an idle machine.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.runs.launch import reserved_domain, ros_env, start_graph, supervise
from hydraulic_loading.scenarios import load_scenario

TRACER = r'''
import atexit, json, os, time
_out = os.environ.get("HL_HOPS_TRACE")
if _out:
    import rclpy.node, rclpy.publisher
    _ev = []
    _now = time.monotonic_ns
    _cpu = time.process_time_ns  # this process, all its threads (the executor's and Fast DDS's)
    _name = [None]
    def _k(msg):
        st = getattr(getattr(msg, "header", None), "stamp", None)
        if st is None:
            st = getattr(msg, "clock", None)
        return -1 if st is None else round((st.sec * 10**9 + st.nanosec) / PERIOD_NS)
    _pub = rclpy.publisher.Publisher.publish
    def publish(self, msg):
        t0 = _now()
        _pub(self, msg)
        _ev.append(("pub", self.topic_name, _k(msg), t0, _now(), _cpu()))
    rclpy.publisher.Publisher.publish = publish
    _sub = rclpy.node.Node.create_subscription
    def create_subscription(self, msg_type, topic, callback, *a, **kw):
        node = self.get_name()
        _name[0] = _name[0] or node
        def traced(msg):
            _ev.append(("sub:" + node, topic, _k(msg), _now(), 0, _cpu()))
            return callback(msg)
        return _sub(self, msg_type, topic, traced, *a, **kw)
    rclpy.node.Node.create_subscription = create_subscription
    @atexit.register
    def _dump():
        with open(os.path.join(_out, f"{os.getpid()}.json"), "w") as fh:
            json.dump({"node": _name[0], "events": _ev}, fh)
'''

SEGMENTS = (
    ("simulator: valve_command in -> first sample out (physics)", "valve@sim", "joint@pub0"),
    ("simulator: publishing the four samples", "joint@pub0", "force@pub1"),
    ("load_cell: published -> impedance_controller callback", "force@pub1", "force@outer"),
    ("impedance_controller: load_cell in -> position_command out", "force@outer", "cmd@pub1"),
    ("position_command: published -> position_controller callback", "cmd@pub1", "cmd@inner"),
    ("position_controller: last input -> valve_command out", "last@inner", "valve@pub1"),
    ("valve_command: published -> simulator callback", "valve@pub1", "valve@sim_next"),
)


def trace_run(duration: float) -> tuple[list[dict], float, dict[str, float]]:
    over = {"duration": duration}
    config, path = load_scenario("constant_force", over)
    period_ns = round(config.run.control_period * 1e9)
    with reserved_domain() as domain, tempfile.TemporaryDirectory() as tmp:
        tdir = Path(tmp) / "tracer"
        tdir.mkdir()
        (tdir / "sitecustomize.py").write_text(TRACER.replace("PERIOD_NS", str(period_ns)))
        out = Path(tmp) / "events"
        out.mkdir()
        env = ros_env(domain)
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(tdir), env.get("PYTHONPATH", "")]))
        env["HL_HOPS_TRACE"] = str(out)
        graph = start_graph(path, {"duration": duration, "use_sim_time": True}, env, Path(tmp), False)
        t0 = time.monotonic()
        try:
            supervise(graph, lambda: time.sleep(0.05), 600.0, "bench_simulator", lambda: None)
        finally:
            graph.stop()
        wall = time.monotonic() - t0
        dumps = [json.loads(f.read_text()) for f in out.glob("*.json")]
    events = [e for d in dumps for e in d["events"]]
    return analyse(events, config.run.steps), wall, {d["node"]: cpu_per_step(d["events"], config.run.steps)
                                                     for d in dumps if d["node"]}


def cpu_per_step(events: list[list], steps: int) -> float:
    """CPU time the process used per step (all threads), between its first event of sample 10 and its last of
    sample steps - 10 (the start and the end of the run left out), in microseconds."""
    lo, hi = 10, steps - 10
    inside = [e for e in events if lo <= e[2] <= hi]
    if len(inside) < 2:
        return float("nan")
    first, last = min(inside, key=lambda e: e[3]), max(inside, key=lambda e: e[3])
    return (last[5] - first[5]) / 1e3 / (last[2] - first[2] or 1)


def analyse(events: list[list], steps: int) -> tuple[list[dict], dict[str, float], float]:
    at: dict[tuple[str, int], int] = {}
    inner_last: dict[int, int] = defaultdict(int)
    deliveries: dict[str, int] = defaultdict(int)
    names = {"/rig/joint_states": "joint", "/rig/load_cell": "force", "/rig/pressure_a": "pa", "/rig/pressure_b": "pb",
             "/rig/position_command": "cmd", "/rig/valve_command": "valve"}
    for kind, topic, k, t0, t1, _cpu in events:
        short = names.get(topic if topic.startswith("/") else "/rig/" + topic)
        if kind.startswith("sub:"):
            deliveries[topic.split("/")[-1]] += 1
            node = kind[4:]
            if node == "position_controller" and topic.split("/")[-1] in (
                    "joint_states", "pressure_a", "pressure_b", "state_estimate", "position_command"):
                inner_last[k] = max(inner_last[k], t0)
            if short == "force" and node == "impedance_controller":
                at[("force@outer", k)] = t0
            elif short == "cmd" and node == "position_controller":
                at[("cmd@inner", k)] = t0
            elif short == "valve" and node == "bench_simulator":
                at[("valve@sim_next", k)] = t0
                at[("valve@sim", k + 1)] = t0
        elif short is not None:
            at.setdefault((short + "@pub0", k), t0)
            at[(short + "@pub1", k)] = t1
    for k, t in inner_last.items():
        at[("last@inner", k)] = t
    rows = []
    for label, a, b in SEGMENTS:
        d = [(at[(b, k)] - at[(a, k)]) / 1e3 for k in range(10, steps - 10) if (a, k) in at and (b, k) in at]
        d.sort()
        rows.append({"segment": label, "median_us": statistics.median(d) if d else float("nan"),
                     "p90_us": d[int(0.9 * len(d))] if d else float("nan"), "samples": len(d)})
    steps_t = [(at[("valve@sim", k + 1)] - at[("valve@sim", k)]) / 1e3 for k in range(10, steps - 10)
               if ("valve@sim", k) in at and ("valve@sim", k + 1) in at]
    per_step = {t: n / steps for t, n in sorted(deliveries.items())}
    return rows, per_step, statistics.median(steps_t) if steps_t else float("nan")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=1.0, help="simulated seconds (5 000 steps a second)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    (rows, per_step, step_us), wall, cpu = trace_run(args.duration)
    total = sum(r["median_us"] for r in rows)
    cores = os.cpu_count() or 1
    if args.json:
        print(json.dumps({"segments": rows, "sum_of_medians_us": total, "median_step_us": step_us,
                          "deliveries_per_step": per_step, "cpu_us_per_step": cpu, "cores": cores, "wall_s": wall}))
        return 0
    print(f"{'segment of the critical path':<72} {'median us':>9} {'p90 us':>8}")
    for r in rows:
        print(f"{r['segment']:<72} {r['median_us']:>9.0f} {r['p90_us']:>8.0f}")
    print(f"{'sum of the medians':<72} {total:>9.0f}")
    print(f"{'median step (valve_command in -> the next one in, at the simulator)':<72} {step_us:>9.0f}"
          f"   = {1e6 / step_us:.0f} steps/s (traced)")
    print("\ncallbacks run per step, by topic (every process): "
          + ", ".join(f"{t} {n:.2f}" for t, n in per_step.items())
          + f"; total {sum(per_step.values()):.1f}")
    print("CPU per step, by process (all threads): " + ", ".join(f"{n} {c:.0f} us" for n, c in sorted(cpu.items()))
          + f"; total {sum(cpu.values()):.0f} us = {sum(cpu.values()) / cores:.0f} us a step on {cores} cores "
          f"(the step cannot be shorter: {cores * 1e6 / sum(cpu.values()):.0f} steps/s at most)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
