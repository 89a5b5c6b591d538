"""A finished run: its configuration, time series, metrics and timing (whatever ran it: offline, in real time, on
the graph)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .core.config import RigConfig


@dataclass
class RunResult:
    """A finished run: its configuration, time series, metrics and timing."""

    config: RigConfig
    series: dict[str, np.ndarray]
    metrics: dict[str, Any]
    wall_time_s: float
    extra: dict[str, Any] = field(default_factory=dict)
    procedure_log: list[tuple[float, dict[str, Any]]] = field(default_factory=list)  # /rig/procedure_status's
    cycle_log: list[tuple[float, ...]] = field(default_factory=list)  # /rig/cycle_records': (t, values...)

    @property
    def ran_s(self) -> float:
        """Simulated time the run covered (shorter than run.duration when a stop or a procedure's end ended it)."""
        t = self.series.get("time")
        if t is None or t.size == 0:
            return 0.0
        return float(t[-1]) + self.config.run.control_period

    def summary(self) -> dict[str, Any]:
        """The JSON object ``simulate --json`` prints."""
        run = self.config.run
        return {
            "scenario": run.scenario,
            "damping": self.config.outer.damping_mode,
            "position_law": self.config.inner.resolved_law,
            "valve_natural_frequency_hz": self.config.valve.natural_frequency,
            "control_period_s": run.control_period,
            "duration_s": run.duration,
            "ran_s": self.ran_s,
            "wall_time_s": self.wall_time_s,
            "real_time_factor": self.ran_s / self.wall_time_s if self.wall_time_s > 0 else None,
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
