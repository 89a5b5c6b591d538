"""A scenario on the node graph: the run tool's job (children, recording, metrics like `simulate`)."""

from __future__ import annotations

import math
import os
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..contract import trip_of
from ..core.analysis.run_metrics import run_metrics
from ..series import to_series
from .launch import GraphError, reserved_domain, ros_env, start_graph, supervise
from .offline import RunResult

# lockstep flow control: the simulator pauses while the recorder or the collector is this many samples behind
# (resumes at half). Below the topics' KEEP_LAST depth (1000): a reader's history cannot overflow before the pause
RECORDER_WINDOW = 500


def run_on_graph(
    config: Any, scenario_path: Path, overrides: dict[str, Any], pacing: str, composed: bool,
    out: Path | None, progress: Callable[[float, float], None] | None = None, domain_id: int | None = None,
    on_start: Callable[[int], None] | None = None, record: bool = False,
) -> RunResult:
    """Run ``config`` on the four nodes; with ``record`` a bag_recorder writes ``out``/bag and the
    metrics come from that bag, else a live collector in this process gathers the samples."""
    import rclpy

    from ..ros.collector import Collector
    from ..ros.spin import make_executor

    n_steps = config.run.steps
    # the recorder or the collector reports its progress (recorder_status): lockstep waits for it, loss-free
    params = {"use_sim_time": True, **overrides, "pacing": pacing, "extra_subscribers": 1,
              "recorder_window": RECORDER_WINDOW}
    with reserved_domain(domain_id) as domain, tempfile.TemporaryDirectory(prefix="hl-run-") as tmp:
        base = out if out is not None else Path(tmp)
        log_dir = base / "logs"
        log_dir.mkdir(parents=True, exist_ok=True)
        bag = base / "bag"
        env = ros_env(domain)
        for key in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE", "FASTRTPS_DEFAULT_PROFILES_FILE"):
            os.environ[key] = env[key]
        extra = []
        if record:
            if not composed:  # composed, the recorder runs in the rig's process (in-process delivery)
                extra.append(("bag_recorder", [sys.executable, "-m", "hydraulic_loading.nodes.bag_recorder",
                                               "--ros-args", "-p", f"bag_path:={bag}"]))
        rclpy.init(args=[])
        collector = None if record else Collector(config.run.control_period)
        ex = make_executor()
        if collector is not None:
            ex.add_node(collector)
        graph = start_graph(scenario_path, params, env, log_dir, composed, extra, bag if record else None)
        if on_start is not None:
            on_start(domain)
        t0 = time.perf_counter()
        diagnostics: dict[str, str] = {}
        try:
            def spin_once() -> None:
                if collector is not None:
                    ex.spin_once(timeout_sec=0.01)
                else:
                    time.sleep(0.02)

            def tick() -> None:
                if progress is not None and collector is not None:
                    progress(len(collector.assembler.rows) * config.run.control_period, config.run.duration)

            supervise(graph, spin_once, 120.0 + n_steps / 100.0, "composed" if composed else "bench_simulator", tick)
            wall = time.perf_counter() - t0
            if collector is not None:  # drain what is in flight: until complete or 2 s without a new row
                seen, quiet_since = -1, time.monotonic()
                while len(collector.assembler.rows) < n_steps and time.monotonic() - quiet_since < 2.0:
                    ex.spin_once(timeout_sec=0.01)
                    if len(collector.assembler.rows) != seen:
                        seen, quiet_since = len(collector.assembler.rows), time.monotonic()
                diagnostics = dict(collector.diagnostics)
        finally:
            try:
                graph.stop(timeout=60.0, progress=_say if sys.stderr.isatty() else None)
                if collector is not None:
                    ex.remove_node(collector)
                    collector.destroy_node()
            finally:
                rclpy.try_shutdown()  # whatever failed above, the next run in this process can init
        if record:
            from ..bags.reader import bag_series, open_bag, recorded_procedure

            if graph.exit_codes.get("bag_recorder") not in (0, None):
                raise GraphError(f"bag_recorder exited with {graph.exit_codes['bag_recorder']}; see {log_dir}")
            contents = open_bag(bag)
            series, loss = bag_series(contents, config.run.control_period)
            diagnostics = _last_diagnostics(contents)
            trips = [trip_of({kv.key: kv.value for kv in st.values}) for msg in contents.decoded("/diagnostics")
                     for st in msg.status if st.name.startswith("safety: ")]
            status = contents.decoded("/rig/safety_status")
            safety = {kv.key: kv.value for kv in status[-1].values} if status else {}
            procedure = recorded_procedure(contents)
        else:
            trips, safety, procedure = collector.trips, {}, collector.procedure
            # gaps where the bench published no sample: a late realtime tick skipped it, or a sensor dropout
            rows = collector.assembler.rows_in_order()
            series = to_series(rows) if rows else None
            loss = {"samples_complete": len(rows), "samples_seen": n_steps, "samples_lost": n_steps - len(rows)}
        if series is None or len(series["time"]) < 2:
            raise GraphError(f"the graph produced {loss['samples_complete']} of {n_steps} complete samples; see {log_dir}")
        # samples the bench never published (skipped by a late realtime tick, lost to a dropout) are gaps: its own
        # count says how far it got
        step = diagnostics.get("step")
        ended_early = int(step) < n_steps if step is not None else len(series["time"]) < n_steps
        ended_early = ended_early and (procedure is None or procedure.get("state") != "ended")  # a procedure's end
        if out is None and record:
            bag = None  # the temporary bag is gone with the run
    graph_wall = float(diagnostics.get("run_wall_s", "nan"))
    ran = int(step) if step is not None else len(series["time"])  # steps the bench took
    result = RunResult(config, series, run_metrics(config, series), wall)
    result.extra = {
        "pacing": pacing, "composed": composed,
        "steps_per_second": ran / graph_wall if math.isfinite(graph_wall) and graph_wall > 0 else ran / wall,
        "deadline_misses": int(diagnostics.get("deadline_misses", 0) or 0),
        "overruns": int(diagnostics.get("overruns", 0) or 0),  # realtime: ticks more than a period late
        "resends": int(diagnostics.get("resends", 0) or 0),  # lockstep: samples sent again (a command came late)
        "samples_skipped": int(diagnostics.get("samples_skipped", 0) or 0),  # realtime: passed by a late tick
        "latency_p50_s": float(diagnostics.get("latency_p50_s", "nan")),
        "latency_p99_s": float(diagnostics.get("latency_p99_s", "nan")),
        "bag": str(bag) if record and bag is not None else None,
        "samples_lost": loss["samples_lost"],
        "ended_early_at_s": float(series["time"][-1]) if ended_early else None,
        # the keys `simulate --json` has (from the recorded /diagnostics and the latched /rig/safety_status)
        "trips": trips,
        "safety_action": safety.get("action", trips[-1]["action"] if trips else "none"),
        "invalid_samples": int(safety["invalid_samples"]) if "invalid_samples" in safety else None,
    }
    if procedure is not None:
        result.extra["procedure"] = procedure
    return result


def _say(text: str) -> None:
    print(f"\r{text}", end="", file=sys.stderr, flush=True)


def _last_diagnostics(contents: Any) -> dict[str, str]:
    out: dict[str, str] = {}
    for msg in contents.decoded("/diagnostics"):
        for st in msg.status:
            if st.hardware_id == "bench_simulator":
                out = {kv.key: kv.value for kv in st.values}
    return out
