"""Realtime runner: the control stages in one fixed-rate loop on the wall clock, reading and writing a hardware
interface (``hydraulic-loading realtime``). The same RunResult as the offline runner (series, metrics, a bag),
plus what the loop held (``realtime`` in the summary)."""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import asdict
from typing import Any

from ..core.analysis.run_metrics import run_metrics
from ..core.config import RigConfig
from ..core.control.procedure import ProcedureRunner, build_programme
from ..core.control.spectra import LoadSpectrum
from ..core.loop import ControlCore
from ..hardware import HardwareError, load
from ..hardware.interface import HardwareSample, SystemInterface
from ..realtime.loop import FixedRateLoop, LoopParams, set_realtime_priority, tick_row
from ..series import to_series
from .offline import RunResult


def run_realtime(config: RigConfig, hardware: str | SystemInterface = "simulated",
                 loop_params: LoopParams | None = None, spectrum: LoadSpectrum | None = None,
                 clock: Callable[[], float] | None = None, sleep: Callable[[float], None] | None = None,
                 should_stop: Callable[[], bool] | None = None) -> RunResult:
    """Run ``config`` for its duration on ``hardware`` (a name from hardware.available(), or an instance)."""
    spectrum = spectrum or build_programme(config.spectrum)
    hw = load(hardware) if isinstance(hardware, str) else hardware
    hw.configure(config)
    core = ControlCore(config, spectrum)
    rows: list[tuple[float, ...]] = []
    append = rows.append

    def on_tick(k: int, hs: HardwareSample, out: Any, est: Any, valve: Any) -> None:
        r = tick_row(hs, out, est, valve)
        if r is not None:  # None: a dropout, nothing measured to record
            append(r)

    lp = loop_params or LoopParams()
    kw: dict[str, Any] = {}
    if clock is not None:
        kw["clock"] = clock
    if sleep is not None:
        kw["sleep"] = sleep
    loop = FixedRateLoop(hw, core, lp, on_tick, **kw)
    if should_stop is not None:
        loop.should_stop = should_stop
    realtime_os = {"sched_fifo": set_realtime_priority(lp.priority) if clock is None else False}
    try:
        stats = loop.run(config.run.duration)
    except HardwareError as exc:
        loop.stop_reason = f"hardware failed: {exc}"
        stats = loop.stats
    finally:
        if realtime_os["sched_fifo"]:
            os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
    if not rows:
        raise HardwareError(f"no sample was controlled ({loop.stop_reason or 'the hardware gave none'})")
    series = to_series(rows)
    result = RunResult(config, series, run_metrics(config, series, spectrum), stats.wall_time)
    sup = core.outer_stage.supervisor
    result.extra["trips"] = [asdict(tr) for tr in sup.trips]
    result.extra["safety_action"] = sup.action
    result.extra["invalid_samples"] = sup.invalid_samples
    result.extra["realtime"] = {**stats.summary(), **realtime_os,
                                "hardware": hardware if isinstance(hardware, str) else type(hardware).__name__,
                                "stop_reason": loop.stop_reason}
    result.metrics["detections"]["force_offset_n"] = core.outer_stage.law.tare.offset
    result.metrics["detections"]["force_noise_n"] = core.outer_stage.law.tare.sigma
    if isinstance(spectrum, ProcedureRunner):
        result.extra["procedure"] = spectrum.summary()
        result.procedure_log = spectrum.status_log
        result.cycle_log = spectrum.cycle_log
    return result


def run_realtime_node(config: RigConfig, scenario_path: Any, overrides: dict[str, Any], out: Any = None,
                      hardware: str = "simulated", domain_id: int | None = None,
                      on_start: Callable[[int], None] | None = None) -> RunResult:
    """The ``realtime_controller`` executable in a ROS_DOMAIN_ID of its own (what ``run --pacing realtime`` does):
    live parameters and monitoring on the domain while it runs; its bag and summary read back at the end."""
    import json
    import subprocess
    import tempfile
    from pathlib import Path

    from ..bags.reader import bag_series, open_bag
    from .launch import GraphError, die_with_parent, node_command, reserved_domain, ros_env, tail, write_overrides

    with reserved_domain(domain_id) as domain, tempfile.TemporaryDirectory(prefix="hl-rt-") as tmp:
        base = Path(out) if out is not None else Path(tmp)
        logs = base / "logs"
        logs.mkdir(parents=True, exist_ok=True)
        params = {**overrides, "hardware": hardware, "bag_path": str(base / "run")}
        cmd = node_command("realtime_controller", Path(scenario_path), write_overrides(params, logs))
        log = logs / "realtime_controller.log"
        with log.open("w") as fh:
            proc = subprocess.Popen(cmd, env=ros_env(domain), stdout=fh, stderr=subprocess.STDOUT,
                                    stdin=subprocess.DEVNULL, start_new_session=True, preexec_fn=die_with_parent)
        if on_start is not None:
            on_start(domain)
        try:
            code = proc.wait(timeout=60.0 + 3.0 * config.run.duration)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
            raise GraphError(f"realtime_controller did not finish; its log ends:\n{tail(log)}") from None
        except BaseException:
            proc.send_signal(2)
            proc.wait(timeout=10.0)
            raise
        metrics = base / "run" / "metrics.json"
        if code not in (0, 3, 5) or not metrics.is_file():
            raise GraphError(f"realtime_controller exited with {code}; its log ends:\n{tail(log)}")
        summary = json.loads(metrics.read_text())
        series, _ = bag_series(open_bag(base / "run" / "bag"), config.run.control_period)
    # the metrics are the loop's own, over every tick it controlled (a skipped sample is a gap the bag reader would
    # cut the series at; the series here is its longest gap-free stretch, for plots)
    keys = ("headline", "events", "estimator", "observer", "sine", "contact", "valve", "detections", "headline_measured")
    result = RunResult(config, series or {}, {k: summary[k] for k in keys}, float(summary.get("wall_time_s") or 0.0))
    result.extra.update({k: summary[k] for k in ("realtime", "trips", "safety_action", "peak_true_force_n")
                         if k in summary})
    result.extra["bag"] = str(base / "run" / "bag") if out is not None else None
    return result
