"""Realtime runner: the control stages in one fixed-rate loop on the wall clock, reading and writing a hardware
interface (``hydraulic-loading realtime``). The same RunResult as the offline runner (series, metrics, a bag),
plus what the loop held (``realtime`` in the summary)."""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import asdict
from typing import Any

from ..core.loop import ControlCore, StepRecord
from ..core.params import RigConfig
from ..core.plant import GroundTruth
from ..core.run_metrics import run_metrics
from ..core.spectra import LoadSpectrum, build_spectrum
from ..hardware import HardwareError, load
from ..hardware.interface import HardwareSample, SystemInterface
from ..realtime.loop import FixedRateLoop, LoopParams, set_realtime_priority
from ..series import row, to_series
from .offline import RunResult

_NO_TRUTH = GroundTruth(*([math.nan] * 8))


def run_realtime(config: RigConfig, hardware: str | SystemInterface = "simulated",
                 loop_params: LoopParams | None = None, spectrum: LoadSpectrum | None = None,
                 clock: Callable[[], float] | None = None, sleep: Callable[[float], None] | None = None,
                 should_stop: Callable[[], bool] | None = None) -> RunResult:
    """Run ``config`` for its duration on ``hardware`` (a name from hardware.available(), or an instance)."""
    spectrum = spectrum or build_spectrum(config.spectrum)
    hw = load(hardware) if isinstance(hardware, str) else hardware
    hw.configure(config)
    core = ControlCore(config, spectrum)
    rows: list[tuple[float, ...]] = []
    append = rows.append

    def on_tick(k: int, hs: HardwareSample, out: Any, est: Any, valve: Any) -> None:
        sample = hs.raw or hs.sample
        if sample is None:
            return  # a dropout: nothing measured to record
        append(row(StepRecord(sample, hs.truth or _NO_TRUTH, out, est, valve)))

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
    return result
