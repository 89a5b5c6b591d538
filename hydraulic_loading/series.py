"""The series schema: the columns every run produces, below everything that reads or writes series.

The offline runner builds rows from its StepRecords, the node graph and the bag reader assemble the same
columns from the contract's messages, the analysis reads them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .core.loop import StepRecord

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
