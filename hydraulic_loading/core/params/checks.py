"""Type and range checks of parameter values, the checks across a part's fields, renamed names, descriptions."""

from __future__ import annotations

import math
from dataclasses import MISSING
from typing import Any

from ..schema import ParameterError, leaves, replace_leaves
from .bench import FaultParams
from .control import EstimatorParams, InnerParams, SpectrumParams


def _check_value(name: str, f: Any, value: Any) -> Any:
    """Type-coerce and range-check one field value; raise ParameterError with the reason."""
    meta = f.metadata
    default = f.default if f.default is not MISSING else f.default_factory()
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ParameterError(name, f"expected true/false, got {value!r}")
        return value
    if isinstance(default, tuple):
        if not isinstance(value, (list, tuple)):
            raise ParameterError(name, f"expected a list, got {value!r}")
        items = tuple(value)
        for item in items:
            if isinstance(item, float) and not math.isfinite(item):
                raise ParameterError(name, f"list holds a non-finite value {item!r}")
        return items
    if isinstance(default, str):
        if not isinstance(value, str):
            raise ParameterError(name, f"expected a string, got {value!r}")
        if meta.get("choices") and value not in meta["choices"]:
            raise ParameterError(name, f"'{value}' is not one of {', '.join(meta['choices'])}")
        return value
    if isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                value = int(value)
            else:
                raise ParameterError(name, f"expected an integer, got {value!r}")
    else:
        if isinstance(value, int) and not isinstance(value, bool):
            # as rclpy: an INTEGER is not a DOUBLE (declare_parameter raises InvalidParameterTypeException)
            raise ParameterError(name, f"expected a floating-point number, got the integer {value}; write {value}.0")
        if isinstance(value, bool) or not isinstance(value, float):
            raise ParameterError(name, f"expected a number, got {value!r}")
        if math.isnan(value):
            raise ParameterError(name, "is NaN")
    low, high = meta.get("low"), meta.get("high")
    if (low is not None and value < low) or (high is not None and value > high):
        unit = f" {meta['unit']}" if meta.get("unit") else ""
        raise ParameterError(name, f"{value} is outside [{low}, {high}]{unit}")
    if isinstance(value, float) and math.isinf(value) and not (high is not None and math.isinf(high)):
        raise ParameterError(name, "must be finite")
    return value


# parameters that were renamed: an old name is refused with the new one (params files, --set, -p)
NOMINAL = "the observer and the position laws share one nominal model of the plant (nominal.*)"
GROUPED = "the force loop's parameters are grouped by concern (outer.tare, impedance, variable, scheduled, hold, harmonic)"
CLASSICAL = "the classical position law's parameters are a group of their own (inner.classical)"
RENAMED: dict[str, tuple[str, str]] = {
    "observer.input_gain": ("nominal.input_gain", NOMINAL),
    "inner.input_gain": ("nominal.input_gain", NOMINAL),
    "observer.supply_pressure": ("nominal.supply_pressure", NOMINAL),
    "inner.supply_pressure": ("nominal.supply_pressure", NOMINAL),
    "observer.nominal_beta_1": ("nominal.beta_1", NOMINAL),
    "inner.nominal_beta_1": ("nominal.beta_1", NOMINAL),
    "observer.nominal_beta_2": ("nominal.beta_2", NOMINAL),
    "inner.nominal_beta_2": ("nominal.beta_2", NOMINAL),
    "inner.piston_area": ("nominal.piston_area", NOMINAL),
    "inner.piston_mass": ("nominal.piston_mass", NOMINAL),
    "outer.tare_time": ("outer.tare.time", GROUPED),
    "outer.force_noise_floor": ("outer.tare.noise_floor", GROUPED),
    "outer.impedance_mass": ("outer.impedance.mass", GROUPED),
    "outer.impedance_damping": ("outer.impedance.damping", GROUPED),
    "outer.impedance_stiffness": ("outer.impedance.stiffness", GROUPED),
    "outer.damping_initial": ("outer.variable.initial", GROUPED),
    "outer.damping_range": ("outer.variable.range", GROUPED),
    "outer.damping_sigma": ("outer.variable.sigma", GROUPED),
    "outer.damping_rate_threshold": ("outer.variable.rate_threshold", GROUPED),
    "outer.damping_rate_sigmas": ("outer.variable.rate_sigmas", GROUPED),
    "outer.scheduled_bandwidth": ("outer.scheduled.bandwidth", GROUPED),
    "outer.scheduled_damping_ratio": ("outer.scheduled.damping_ratio", GROUPED),
    "outer.integral_bandwidth": ("outer.scheduled.integral_bandwidth", GROUPED),
    "outer.noise_reference": ("outer.scheduled.noise_reference", GROUPED),
    "outer.force_sensor_bandwidth": ("outer.scheduled.force_sensor_bandwidth", GROUPED),
    "outer.approach_speed": ("outer.scheduled.approach_speed", GROUPED),
    "outer.loading_speed": ("outer.scheduled.loading_speed", GROUPED),
    "outer.approach_deceleration": ("outer.scheduled.approach_deceleration", GROUPED),
    "outer.integral_band": ("outer.hold.band", GROUPED),
    "outer.hold_time": ("outer.hold.time", GROUPED),
    "outer.hold_bandwidth_scale": ("outer.hold.bandwidth_scale", GROUPED),
    "outer.tracking_integral_bandwidth": ("outer.hold.tracking_bandwidth", GROUPED),
    "outer.harmonic_gain": ("outer.harmonic.gain", GROUPED),
    "outer.harmonic_tracking_gain": ("outer.harmonic.tracking_gain", GROUPED),
    "outer.harmonic_adaptive_floor": ("outer.harmonic.adaptive_floor", GROUPED),
    "outer.harmonics": ("outer.harmonic.count", GROUPED),

    "inner.feedforward_lead": ("inner.classical.feedforward_extra_lead", "the zero-order hold's T/2 is now counted "
                               "from control_period; give only the lead beyond it (the old default 1e-4 s is 0.0 at 0.2 ms)"),
    "inner.position_gain": ("inner.classical.position_gain", CLASSICAL),
    "inner.feedforward_extra_lead": ("inner.classical.feedforward_extra_lead", CLASSICAL),
    "inner.feedforward_adaptation": ("inner.classical.feedforward_adaptation", CLASSICAL),
    "inner.position_integral": ("inner.classical.position_integral", CLASSICAL),
    "inner.integral_speed_limit": ("inner.classical.integral_speed_limit", CLASSICAL),
    "inner.integral_acceleration_limit": ("inner.classical.integral_acceleration_limit", CLASSICAL),
    "inner.pressure_feedback": ("inner.classical.pressure_feedback", CLASSICAL),
    "inner.pressure_highpass": ("inner.classical.pressure_highpass", CLASSICAL),
}


def renamed(name: str) -> ParameterError | None:
    """The error for a renamed parameter's old name, else None."""
    if name not in RENAMED:
        return None
    new, why = RENAMED[name]
    return ParameterError(name, f"renamed to {new}: {why}")


def coerce(obj: Any, values: dict[str, Any], prefix: str = "", check: bool = True) -> Any:
    """A copy of dataclass ``obj`` with ``values`` applied after type and range checks
    (and, with ``check``, the checks across its fields)."""
    by_name = {name: f for name, f, _ in leaves(obj)}
    clean = {}
    for name, value in values.items():
        if name not in by_name:
            err = renamed(prefix + name)
            if err is not None:
                raise err
            import difflib

            near = difflib.get_close_matches(name, list(by_name), n=3)
            hint = f" (did you mean {', '.join(prefix + n for n in near)}?)" if near else ""
            raise ParameterError(prefix + name, f"unknown parameter{hint}")
        clean[name] = _check_value(prefix + name, by_name[name], value)
    new = replace_leaves(obj, clean)
    if check:
        cross_check(new, prefix)
    return new


NON_NEGATIVE_FAULTS = {"latency": "a delay in s", "noise_burst": "a noise std", "supply_loss": "a supply factor"}


def cross_check(obj: Any, prefix: str = "") -> None:
    """Checks that involve more than one field of a part."""
    if isinstance(obj, InnerParams):
        for i in (1, 2):
            lo, hi, init = (getattr(obj, f"beta_{i}_{s}") for s in ("min", "max", "initial"))
            if not lo <= init <= hi:
                raise ParameterError(
                    f"{prefix}beta_{i}_initial", f"{init} lies outside its bounds [{lo}, {hi}]; widen the bounds"
                )
    if isinstance(obj, EstimatorParams):
        if not obj.stiffness_min <= obj.initial_stiffness <= obj.stiffness_max:
            raise ParameterError(
                f"{prefix}initial_stiffness",
                f"{obj.initial_stiffness} lies outside [{obj.stiffness_min}, {obj.stiffness_max}]; widen the bounds",
            )
    if isinstance(obj, SpectrumParams):
        if obj.kind == "steps":
            if len(obj.step_times) != len(obj.step_values) or not obj.step_times:
                raise ParameterError(f"{prefix}step_values", "needs one value per entry of step_times")
            if any(b <= a for a, b in zip(obj.step_times, obj.step_times[1:], strict=False)):
                raise ParameterError(f"{prefix}step_times", "must increase strictly")
        if obj.kind == "block":
            n = len(obj.segment_kinds)
            for name in ("segment_durations", "segment_levels", "segment_amplitudes", "segment_frequencies", "segment_repeats"):
                if len(getattr(obj, name)) != n:
                    raise ParameterError(f"{prefix}{name}", f"needs {n} entries, one per segment_kinds entry")
            for kind in obj.segment_kinds:
                if kind not in ("ramp", "dwell", "sine"):
                    raise ParameterError(f"{prefix}segment_kinds", f"'{kind}' is not one of ramp, dwell, sine")
            if any(d <= 0 for d in obj.segment_durations):
                raise ParameterError(f"{prefix}segment_durations", "every duration must be positive")
        if obj.kind == "csv" and not obj.csv_path:
            raise ParameterError(f"{prefix}csv_path", "a csv spectrum needs csv_path")
    if isinstance(obj, FaultParams) and obj.kind in NON_NEGATIVE_FAULTS and not obj.magnitude >= 0.0:
        raise ParameterError(f"{prefix}magnitude", f"a {obj.kind} fault's magnitude ({NON_NEGATIVE_FAULTS[obj.kind]}) "
                             f"must be >= 0, got {obj.magnitude:g}")


def describe(obj_type: type) -> list[dict[str, Any]]:
    """Field name, default, description, unit and range of a parameter dataclass (for docs and ROS)."""
    return [{"name": name, "default": default, **f.metadata} for name, f, default in leaves(obj_type)]



def choices_of(obj_type: type, name: str) -> tuple[str, ...]:
    """The allowed values of a string parameter (its metadata: one source for YAML, ROS, the CLI and docs)."""
    return tuple(next(f for n, f, _ in leaves(obj_type) if n == name).metadata["choices"])
