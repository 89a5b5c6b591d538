"""The realtime loop in a process of its own (no ROS in it): the ROS shell (nodes.realtime_controller) stays in
the parent, so its executor never holds the interpreter the loop needs (one interpreter lock per process).

Parent -> loop, over a pipe, read at step boundaries: ``("params", part, obj)`` an accepted parameter set (ramped
in here over ``ramp_time``), ``("reset",)`` clear the latched safety action, ``("stop",)`` end the run (valve null).
Loop -> parent, every ``monitor_every`` ticks after the command is out: a Snapshot on a pipe of its own written
without blocking (frames below PIPE_BUF are written whole or not at all: a shell that does not read, or is
stopped, costs the loop nothing, and the dropped snapshots are counted); at the end ``("done", summary)``. The loop
also ends when the parent dies (PR_SET_PDEATHSIG).
"""

from __future__ import annotations

import os
import signal
from dataclasses import asdict, dataclass, field
from typing import Any

from ..core.config import RigConfig
from ..core.control.ramp import StagedChanges
from ..core.loop import ControlCore
from ..hardware import HardwareError, load
from .loop import FixedRateLoop, LoopParams, set_realtime_priority, tick_row


@dataclass
class Snapshot:
    """What the monitor publishes: the newest tick's values, and the loop's counters and timings since the last."""

    k: int
    sample: tuple[float, float, float, float, float] | None  # t, x_p, F_1, P_A, P_B
    command: tuple[float, float, float, float, float]  # x_c raw, feed-forward r1..r3, valve enable
    force_reference: float
    estimate: tuple[float, float, float]
    valve: tuple[float, float, float, float, float]  # u, U, saturated, x_c, x_c'
    counters: dict[str, int]
    latency: list[float] = field(default_factory=list)
    lateness: list[float] = field(default_factory=list)
    action: str = "none"
    trips: list[dict[str, Any]] = field(default_factory=list)  # the new ones


FRAME_MAX = 4096  # PIPE_BUF on Linux: a write this size or smaller to a pipe is atomic


def frame(snap: Snapshot) -> bytes:
    """A length-prefixed pickled snapshot no longer than FRAME_MAX (its timing lists keep their newest values)."""
    import pickle

    while True:
        data = pickle.dumps(snap, protocol=pickle.HIGHEST_PROTOCOL)
        if len(data) + 4 <= FRAME_MAX or not snap.latency:
            return len(data).to_bytes(4, "little") + data
        keep = len(snap.latency) // 2
        snap.latency, snap.lateness = snap.latency[-keep:] if keep else [], snap.lateness[-keep:] if keep else []


def unframe(buffer: bytearray) -> list[Snapshot]:
    """The complete snapshots at the start of ``buffer`` (removed from it)."""
    import pickle

    out = []
    while len(buffer) >= 4:
        n = int.from_bytes(buffer[:4], "little")
        if len(buffer) < 4 + n:
            break
        out.append(pickle.loads(bytes(buffer[4:4 + n])))
        del buffer[:4 + n]
    return out


def _die_with_parent() -> None:
    try:
        import ctypes

        ctypes.CDLL("libc.so.6").prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def loop_process(config: RigConfig, hardware: str, loop_params: LoopParams, conn: Any, monitor: Any,
                 monitor_every: int, ramp_time: float, bag_path: str = "") -> None:
    """The child's main: run the loop, take commands on ``conn``, write snapshots to ``monitor`` (a write-only
    Connection used as a raw non-blocking pipe), write the bag, send the summary on ``conn``."""
    _die_with_parent()
    monitor_fd = monitor.fileno()
    os.set_blocking(monitor_fd, False)
    stop = {"flag": False}
    signal.signal(signal.SIGTERM, lambda *_: stop.update(flag=True))
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides (it sends stop)
    # realtime priority before the hardware is configured: the threads a driver starts there (the topics bridge's
    # middleware threads, which deliver its samples) inherit it
    fifo = set_realtime_priority(loop_params.priority)
    try:
        hw = load(hardware)
        hw.configure(config)
    except HardwareError as exc:
        conn.send(("done", {"realtime": {"stop_reason": f"hardware failed: {exc}"}, "trips": [],
                            "safety_action": "none"}))
        return
    core = ControlCore(config)
    staged = StagedChanges({})
    rows: list[tuple[float, ...]] = []
    sent = {"latency": 0, "trips": 0, "dropped": 0}
    loop: FixedRateLoop

    def apply(part: str, obj: Any) -> None:
        if part in ("outer", "estimator", "spectrum", "safety"):
            core.outer_stage.set_params(part, obj)
        elif part == "observer":
            core.observer.observer.set_params(obj)
        elif part == "inner":
            core.inner_stage.set_params(obj)
        elif part == "nominal":
            core.observer.observer.set_nominal(obj)
            core.inner_stage.set_nominal(obj)
        elif part in ("plant", "sensors", "valve") and getattr(hw, "bench", None) is not None:
            hw.bench.set_params(part, obj)  # type: ignore[attr-defined]
        elif part == "realtime":
            loop.params = obj

    def on_tick(k: int, hs: Any, out: Any, est: Any, valve: Any) -> None:
        sample = hs.raw or hs.sample
        r = tick_row(hs, out, est, valve)
        if r is not None:
            rows.append(r)
        if k % monitor_every == 0:
            st, sup = loop.stats, core.outer_stage.supervisor
            snap = Snapshot(
                k, None if sample is None else (sample.time, sample.position, sample.force, sample.pressure_a,
                                                sample.pressure_b),
                (out.position_command, out.feedforward[0], out.feedforward[1], out.feedforward[2],
                 0.0 if core.stopped else 1.0), out.force_reference,
                (est.position, est.velocity, est.acceleration),
                (valve.voltage, valve.flow_input, float(valve.saturated), valve.position_command, valve.velocity_command),
                {"ticks": st.ticks, "deadline_misses": st.misses, "skipped_samples": st.skipped_samples,
                 "max_consecutive_misses": st.max_consecutive_misses, "overrun_trips": st.overrun_trips,
                 "monitor_dropped": sent["dropped"]},
                st.latency[sent["latency"]:], st.lateness[sent["latency"]:], str(sup.action),
                [asdict(t) for t in sup.trips[sent["trips"]:]])
            try:
                os.write(monitor_fd, frame(snap))
                sent["latency"], sent["trips"] = len(st.latency), len(sup.trips)
            except BlockingIOError:
                sent["dropped"] += 1  # the shell is behind: its trips and timings come with the next one
            while conn.poll():
                msg = conn.recv()
                if msg[0] == "params":
                    staged.stage(msg[1], msg[2], ramp_time)
                elif msg[0] == "reset":
                    core.outer_stage.supervisor.reset()
                    core.outer_stage.law.set_action("none", k * config.run.control_period,
                                                    core.outer_stage.safety.unload_rate)
                elif msg[0] == "stop":
                    stop["flag"] = True
        if staged.ramps:
            for part, obj in staged.step(config.run.control_period):
                apply(part, obj)

    loop = FixedRateLoop(hw, core, loop_params, on_tick)
    loop.should_stop = lambda: stop["flag"]
    try:
        loop.run(config.run.duration)
    except HardwareError as exc:
        loop.stop_reason = f"hardware failed: {exc}"
    sup = core.outer_stage.supervisor
    summary: dict[str, Any] = {"realtime": {**loop.stats.summary(), "hardware": hardware, "sched_fifo": fifo,
                                            "stop_reason": loop.stop_reason},
                               "trips": [asdict(t) for t in sup.trips], "safety_action": str(sup.action)}
    if fifo:
        os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
    if rows:  # the specimen's worst moment, where the hardware knows the truth (the simulated bench)
        import math

        peak = max(max(0.0, r[10] * (r[6] - r[11])) for r in rows)  # K_m (x_p - x_e): SERIES_FIELDS 10, 6, 11
        summary["peak_true_force_n"] = peak if math.isfinite(peak) else None
    if bag_path and not rows:
        summary["bag_error"] = "no sample was controlled: nothing to write as a bag"
    elif bag_path:
        try:
            summary["bag"] = str(_write_bag(config, rows, summary, bag_path, loop.stats.wall_time))
        except OSError as exc:
            summary["bag_error"] = f"the bag could not be written to {bag_path}: {exc}"
    try:
        conn.send(("done", summary))
    except (BrokenPipeError, OSError):
        pass


def _write_bag(config: RigConfig, rows: list[tuple[float, ...]], summary: dict[str, Any], path: str,
               wall: float) -> Any:
    from pathlib import Path

    from ..bags.offline_bag import write_run
    from ..core.analysis.run_metrics import run_metrics
    from ..result import RunResult
    from ..series import to_series

    series = to_series(rows)
    result = RunResult(config, series, run_metrics(config, series), wall)
    result.extra.update(summary)
    return write_run(result, Path(path))
