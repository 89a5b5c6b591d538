"""Offline runner: the whole loop in one process, in the canonical order of ``core.loop``."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .core.loop import RigLoop, StepRecord
from .core.metrics import LoadEvent, compute_metrics, load_events
from .core.params import RigConfig
from .core.spectra import LoadSpectrum, build_spectrum

# name -> how to read it from a StepRecord; the order is the column order of saved series
SERIES_FIELDS: dict[str, Callable[[StepRecord], float]] = {
    "time": lambda r: r.sample.time,
    "force_reference": lambda r: r.outer.force_reference,
    "force": lambda r: r.sample.force,
    "measured_position": lambda r: r.sample.position,
    "pressure_a": lambda r: r.sample.pressure_a,
    "pressure_b": lambda r: r.sample.pressure_b,
    "position": lambda r: r.truth.position,
    "velocity": lambda r: r.truth.velocity,
    "acceleration": lambda r: r.truth.acceleration,
    "load_pressure": lambda r: r.truth.load_pressure,
    "stiffness_true": lambda r: r.truth.stiffness,
    "contact_position_true": lambda r: r.truth.contact_position,
    "raw_position_command": lambda r: r.outer.position_command,
    "reference_position": lambda r: r.outer.reference_position,
    "force_error": lambda r: r.outer.force_error,
    "damping": lambda r: r.outer.damping,
    "stiffness_estimate": lambda r: r.outer.stiffness,
    "contact_position_estimate": lambda r: r.outer.contact_position,
    "position_estimate": lambda r: r.estimate.position,
    "velocity_estimate": lambda r: r.estimate.velocity,
    "acceleration_estimate": lambda r: r.estimate.acceleration,
    "position_command": lambda r: r.valve.position_command,
    "valve_voltage": lambda r: r.valve.voltage,
}


@dataclass
class RunResult:
    """A finished run: its configuration, time series, metrics and timing."""

    config: RigConfig
    series: dict[str, np.ndarray]
    metrics: dict[str, Any]
    wall_time_s: float
    extra: dict[str, Any] = field(default_factory=dict)

    def summary(self) -> dict[str, Any]:
        """The JSON object ``simulate --json`` prints."""
        run = self.config.run
        return {
            "scenario": run.scenario,
            "damping": self.config.outer.damping_mode,
            "control_period_s": run.control_period,
            "duration_s": run.duration,
            "wall_time_s": self.wall_time_s,
            "real_time_factor": run.duration / self.wall_time_s if self.wall_time_s > 0 else None,
            "headline": self.metrics["headline"],
            "events": self.metrics["events"],
            "estimator": self.metrics["estimator"],
            "observer": self.metrics["observer"],
            "sine": self.metrics["sine"],
            "contact": self.metrics["contact"],
            "valve": self.metrics["valve"],
            **self.extra,
        }


def run_events(config: RigConfig, spectrum: LoadSpectrum) -> list[LoadEvent]:
    """The load events of a run (approach, steps, stiffness changes within its duration)."""
    dur = config.run.duration
    stiff = [config.plant.stiffness_step_time] if config.plant.stiffness_step_time < dur else []
    return load_events(spectrum.value, spectrum.event_times(dur), stiff)


def run_metrics(config: RigConfig, series: dict[str, np.ndarray], spectrum: LoadSpectrum | None = None) -> dict[str, Any]:
    """Core metrics of a series produced under ``config``."""
    spectrum = spectrum or build_spectrum(config.spectrum)
    run = config.run
    sine_start = run.sine_start if run.headline_event == "sine" or config.spectrum.kind == "sine" else None
    return compute_metrics(series, run_events(config, spectrum), sine_start, {"event": run.headline_event, "time": run.headline_time})


def simulate(
    config: RigConfig,
    progress: Callable[[float, float], None] | None = None,
    spectrum: LoadSpectrum | None = None,
) -> RunResult:
    """Run ``config`` offline to its duration and compute its metrics."""
    spectrum = spectrum or build_spectrum(config.spectrum)
    loop = RigLoop(config, spectrum)
    n = int(round(config.run.duration / config.run.control_period))
    getters = list(SERIES_FIELDS.values())
    cols: list[list[float]] = [[] for _ in getters]
    appends = [c.append for c in cols]
    every = max(1, n // 100)
    t0 = time.perf_counter()
    for k in range(n):
        rec = loop.step()
        for app, get in zip(appends, getters):
            app(get(rec))
        if progress is not None and k % every == 0:
            progress(k * config.run.control_period, config.run.duration)
    wall = time.perf_counter() - t0
    series = {name: np.asarray(col, dtype=float) for name, col in zip(SERIES_FIELDS, cols)}
    if not np.all(np.isfinite(series["force"])):
        bad = float(series["time"][np.flatnonzero(~np.isfinite(series["force"]))[0]])
        raise FloatingPointError(f"the run diverged at t = {bad:.4f} s")
    return RunResult(config, series, run_metrics(config, series, spectrum), wall)
