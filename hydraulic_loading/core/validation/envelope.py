"""The test envelope: settings in range whose consequence is an overload are refused, and a running test's limits
can be tightened live but not widened (the envelope is fixed at its start)."""

from __future__ import annotations

import math
from dataclasses import fields
from typing import TYPE_CHECKING

from ..params import SEVERITY, SafetyParams
from ..schema import ParameterError

if TYPE_CHECKING:
    from ..params import OuterParams, PlantParams, RunParams, SpectrumParams

# limits a live change may lower but not raise, and ones it may raise but not lower (tightening either way)
UPPER = ("contact_force_high", "position_high", "velocity_limit", "pressure_high", "force_error_limit",
         "saturation_time_limit", "contact_overshoot_pct", "max_force_rate", "stuck_samples", "stuck_motion",
         "stale_periods", "stiffness_drop_pct", "fracture_drop_pct", "health_settle_time", "health_confirm_time",
         "force_error_delay", "approach_speed", "approach_contact_speed", "approach_loading_speed", "chatter_limit",
         "chatter_window")
LOWER = ("contact_force_low", "position_low", "pressure_low", "unload_rate", "approach_deceleration")
SWITCHES = ("enforce", "approach_protection", "operator_lock")  # on at start: stay on


def check_programme(run: RunParams, plant: PlantParams, outer: OuterParams, spectrum: SpectrumParams,
                    safety: SafetyParams) -> None:
    """The programme's force and the bench's start within the contact-force limits; the approach no faster than
    the piston can move."""
    from ..control.procedure import build_programme
    from ..params import series_stiffness

    s, p = safety, plant
    lo, hi = build_programme(spectrum).bounds(run.duration)
    name = {"steps": "spectrum.step_values", "block": "spectrum.segment_levels", "csv": "spectrum.csv_path"}.get(
        spectrum.kind, "spectrum.level")
    if hi > s.contact_force_high or lo < s.contact_force_low:
        raise ParameterError(name, f"the programme reaches {lo:g} ... {hi:g} N, outside the contact-force limits "
                             f"safety.contact_force_low/high {s.contact_force_low:g} / {s.contact_force_high:g} N; "
                             "lower the programme or, if the specimen takes it, widen the limits")
    overlap = p.initial_position - p.contact_position
    if overlap > 0.0:
        start = series_stiffness(p.sea_stiffness, p.specimen_stiffness) * overlap
        if start > s.contact_force_high:
            raise ParameterError("plant.initial_position", f"the piston starts {overlap * 1e3:.3g} mm into the specimen "
                                 f"(plant.contact_position {p.contact_position:g} m): {start:.4g} N at t = 0, above "
                                 f"safety.contact_force_high {s.contact_force_high:g} N")
    top = p.valve_flow_gain * p.valve_input_limit * math.sqrt(p.supply_pressure) / p.piston_area
    if outer.scheduled.approach_speed > top:
        raise ParameterError("outer.scheduled.approach_speed", f"{outer.scheduled.approach_speed:g} m/s is above the piston's top "
                             f"speed {top:.3g} m/s (full valve, no load): the command would run ahead of the piston "
                             "and ram the specimen")


def check_tightening(start: SafetyParams, new: SafetyParams) -> None:
    """A live change to the limits may only tighten them against ``start`` (the values the test began with)."""
    def refuse(name: str, what: str) -> None:
        raise ParameterError(f"safety.{name}", f"{what}: a running test's envelope can be tightened, not widened "
                             "(restart the test to widen it)")

    for name in UPPER:
        if getattr(new, name) > getattr(start, name):
            refuse(name, f"{getattr(new, name):g} is above its {getattr(start, name):g} at the start")
    for name in LOWER:
        if getattr(new, name) < getattr(start, name):
            refuse(name, f"{getattr(new, name):g} is below its {getattr(start, name):g} at the start")
    for name in SWITCHES:
        if getattr(start, name) and not getattr(new, name):
            refuse(name, "cannot be switched off")
    for f in fields(SafetyParams):
        if f.name.endswith("_action") and SEVERITY[getattr(new, f.name)] < SEVERITY[getattr(start, f.name)]:
            refuse(f.name, f"{getattr(new, f.name)} is milder than {getattr(start, f.name)} at the start")
