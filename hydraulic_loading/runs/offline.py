"""Offline runner: the whole loop in one process, in the canonical order of ``core.loop``."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path

import numpy as np

from ..core.analysis.run_metrics import run_events, run_metrics
from ..core.config import RigConfig
from ..core.control.procedure import ProcedureRunner, build_programme
from ..core.control.spectra import LoadSpectrum
from ..core.loop import RigLoop
from ..result import RunResult
from ..series import SERIES_FIELDS, row, to_series
from .checkpoint import CheckpointWriter

__all__ = ["SERIES_FIELDS", "RunResult", "run_events", "run_metrics", "simulate", "to_series"]



def simulate(
    config: RigConfig,
    progress: Callable[[float, float], None] | None = None,
    spectrum: LoadSpectrum | None = None,
    checkpoint: Path | None = None,
) -> RunResult:
    """Run ``config`` offline to its duration and compute its metrics; a procedure's checkpoint goes to
    ``checkpoint`` as the run goes (runs.checkpoint)."""
    spectrum = spectrum or build_programme(config.spectrum)
    loop = RigLoop(config, spectrum)
    writer = CheckpointWriter(checkpoint, spectrum, loop.outer.tare) \
        if checkpoint is not None and isinstance(spectrum, ProcedureRunner) else None
    n = config.run.steps
    rows: list[tuple[float, ...]] = []
    append, step = rows.append, loop.step
    every = max(1, n // 100)
    t0 = time.perf_counter()
    for k in range(n):
        append(row(step()))
        if progress is not None and k % every == 0:
            progress(k * config.run.control_period, config.run.duration)
        if writer is not None:
            writer.update(k * config.run.control_period)
        if loop.stopped or loop.finished:
            break  # a `stop` action or the end of a procedure ends the run
    if writer is not None:
        writer.update(n * config.run.control_period, force=True)
    wall = time.perf_counter() - t0
    series = to_series(rows)
    if not np.all(np.isfinite(series["force"])):
        bad = float(series["time"][np.flatnonzero(~np.isfinite(series["force"]))[0]])
        raise FloatingPointError(f"the run diverged at t = {bad:.4f} s")
    result = RunResult(config, series, run_metrics(config, series, spectrum), wall)
    result.extra["trips"] = [asdict(tr) for tr in loop.safety.trips]
    result.extra["safety_action"] = loop.safety.action
    result.extra["invalid_samples"] = loop.safety.invalid_samples
    if isinstance(spectrum, ProcedureRunner):
        result.extra["procedure"] = spectrum.summary()
        result.procedure_log = spectrum.status_log
        result.cycle_log = spectrum.cycle_log
    result.metrics["detections"]["estimator_resets"] = getattr(loop.outer.estimator, "resets", 0)
    result.metrics["detections"]["force_offset_n"] = loop.outer.tare.offset
    result.metrics["detections"]["force_noise_n"] = loop.outer.tare.sigma
    return result
