"""Offline runner: the whole loop in one process, in the canonical order of ``core.loop``."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from .core.loop import RigLoop, StepRecord
from .core.metrics import LoadEvent, compute_metrics, load_events
from .core.params import RigConfig
from .core.spectra import LoadSpectrum, build_spectrum

# columns of a saved series, in order; ``row`` reads them from one StepRecord
SERIES_FIELDS: tuple[str, ...] = (
    "time", "force_reference", "force", "measured_position", "pressure_a", "pressure_b",
    "position", "velocity", "acceleration", "load_pressure", "stiffness_true", "contact_position_true",
    "raw_position_command", "reference_position", "force_error", "force_error_rate", "damping",
    "stiffness_estimate", "contact_position_estimate", "in_contact",
    "position_estimate", "velocity_estimate", "acceleration_estimate",
    "position_command", "velocity_command", "valve_voltage", "valve_saturated",
    "feedforward_velocity", "feedforward_acceleration", "feedforward_jerk",
)


def row(r: StepRecord) -> tuple[float, ...]:
    """One step as a flat tuple in SERIES_FIELDS order."""
    s, g, o, e, v = r.sample, r.truth, r.outer, r.estimate, r.valve
    return (
        s.time, o.force_reference, s.force, s.position, s.pressure_a, s.pressure_b,
        g.position, g.velocity, g.acceleration, g.load_pressure, g.stiffness, g.contact_position,
        o.position_command, o.reference_position, o.force_error, o.force_error_rate, o.damping,
        o.stiffness, o.contact_position, float(o.in_contact),
        e.position, e.velocity, e.acceleration,
        v.position_command, v.velocity_command, v.voltage, float(v.saturated),
        o.feedforward[0], o.feedforward[1], o.feedforward[2],
    )


def to_series(rows: list[tuple[float, ...]]) -> dict[str, np.ndarray]:
    """Rows -> one float array per SERIES_FIELDS column."""
    arr = np.asarray(rows, dtype=float).reshape(-1, len(SERIES_FIELDS))
    return {name: arr[:, i].copy() for i, name in enumerate(SERIES_FIELDS)}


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
            "detections": self.metrics["detections"],
            "headline_measured": self.metrics["headline_measured"],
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
    n = round(config.run.duration / config.run.control_period)
    rows: list[tuple[float, ...]] = []
    append, step = rows.append, loop.step
    every = max(1, n // 100)
    t0 = time.perf_counter()
    for k in range(n):
        append(row(step()))
        if progress is not None and k % every == 0:
            progress(k * config.run.control_period, config.run.duration)
        if loop.stopped:
            break  # a `stop` action ends the run
    wall = time.perf_counter() - t0
    series = to_series(rows)
    if not np.all(np.isfinite(series["force"])):
        bad = float(series["time"][np.flatnonzero(~np.isfinite(series["force"]))[0]])
        raise FloatingPointError(f"the run diverged at t = {bad:.4f} s")
    result = RunResult(config, series, run_metrics(config, series, spectrum), wall)
    result.extra["trips"] = [asdict(tr) for tr in loop.safety.trips]
    result.extra["safety_action"] = loop.safety.action
    result.extra["invalid_samples"] = loop.safety.invalid_samples
    result.metrics["detections"]["estimator_resets"] = getattr(loop.outer.estimator, "resets", 0)
    result.metrics["detections"]["force_offset_n"] = loop.outer.tare.offset
    result.metrics["detections"]["force_noise_n"] = loop.outer.tare.sigma
    return result
