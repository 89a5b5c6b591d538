"""The metrics of a run from its configuration: which load events it has, which headline row (core.analysis.metrics
does the numerics)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..config import RigConfig
from ..control.procedure import build_programme
from ..control.spectra import LoadSpectrum
from .metrics import LoadEvent, compute_metrics, load_events


def run_events(config: RigConfig, spectrum: LoadSpectrum) -> list[LoadEvent]:
    """The load events of a run (approach, steps, stiffness changes within its duration)."""
    dur = config.run.duration
    stiff = [config.plant.stiffness_step_time] if config.plant.stiffness_step_time < dur else []
    if spectrum.stateful:
        return []  # a procedure: its steps are judged by its own records
    return load_events(spectrum.value, spectrum.event_times(dur), stiff, spectrum.start_time)


def run_metrics(config: RigConfig, series: dict[str, np.ndarray], spectrum: LoadSpectrum | None = None) -> dict[str, Any]:
    """Core metrics of a series produced under ``config``."""
    spectrum = spectrum or build_programme(config.spectrum)
    run = config.run
    start = spectrum.start_time  # the headline's and the sine's times are the programme's
    sine_start = start + run.sine_start if run.headline_event == "sine" or config.spectrum.kind == "sine" else None
    return compute_metrics(series, run_events(config, spectrum), sine_start,
                           {"event": run.headline_event, "time": start + run.headline_time})
