"""The configuration of one run: every part's parameters (core.params) and the checks across parts.

It sits above the parameter sets and the checks it runs (core.validation.stability, core.validation.envelope),
so neither imports it back.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from .params import (
    EstimatorParams,
    FaultParams,
    InnerParams,
    NominalParams,
    ObserverParams,
    OuterParams,
    ParameterError,
    PlantParams,
    RunParams,
    SafetyParams,
    SensorParams,
    SpectrumParams,
    ValveParams,
    coerce,
    leaves,
)
from .validation.envelope import check_programme
from .validation.stability import (
    check_control_period,
    check_force_law,
    check_valve,
)

PART_TYPES: dict[str, type] = {
    "plant": PlantParams,
    "sensors": SensorParams,
    "valve": ValveParams,
    "nominal": NominalParams,
    "observer": ObserverParams,
    "inner": InnerParams,
    "estimator": EstimatorParams,
    "outer": OuterParams,
    "spectrum": SpectrumParams,
    "safety": SafetyParams,
    "fault": FaultParams,
}


@dataclass(frozen=True)
class RigConfig:
    """Every parameter of one run, grouped by part (keys in YAML: ``plant.specimen_stiffness`` ...)."""

    run: RunParams = field(default_factory=RunParams)
    plant: PlantParams = field(default_factory=PlantParams)
    sensors: SensorParams = field(default_factory=SensorParams)
    valve: ValveParams = field(default_factory=ValveParams)
    nominal: NominalParams = field(default_factory=NominalParams)
    observer: ObserverParams = field(default_factory=ObserverParams)
    inner: InnerParams = field(default_factory=InnerParams)
    estimator: EstimatorParams = field(default_factory=EstimatorParams)
    outer: OuterParams = field(default_factory=OuterParams)
    spectrum: SpectrumParams = field(default_factory=SpectrumParams)
    safety: SafetyParams = field(default_factory=SafetyParams)
    fault: FaultParams = field(default_factory=FaultParams)

    def with_values(self, flat: dict[str, Any]) -> RigConfig:
        """A copy with flat dotted values applied (``{'outer.damping_mode': 'variable'}``), validated."""
        groups: dict[str, dict[str, Any]] = {}
        for key, value in flat.items():
            part, _, name = key.partition(".")
            if not name:
                part, name = "run", key
            if part not in ("run", *PART_TYPES):
                raise ParameterError(key, f"unknown part '{part}'; known: run, {', '.join(PART_TYPES)}")
            groups.setdefault(part, {})[name] = value
        changes = {}
        for part, values in groups.items():
            current = getattr(self, part)
            changes[part] = coerce(current, values, prefix="" if part == "run" else part + ".")
        new = replace(self, **changes)
        new.check()
        return new

    def check(self) -> None:
        """Checks across parts: the control period against the stability limit of the gains, the position
        law against the servo valve's bandwidth, the impedance damping against a floor for the stiffness estimate,
        the force integral against the position command's bandwidth, the tracking integral against the position loop's."""
        check_control_period(self.run.control_period, self.observer, self.inner)
        # the law against the controller's valve model and, where it is slower, the bench's valve
        for frequency in sorted({self.inner.valve_natural_frequency, self.valve.natural_frequency}):
            check_valve(self.run.control_period, self.observer, self.inner, frequency, self.nominal)
        check_force_law(self.run.control_period, self.outer, self.inner, self.estimator.initial_stiffness, self.nominal)
        check_programme(self.run, self.plant, self.outer, self.spectrum, self.safety)

    def flat(self) -> dict[str, Any]:
        """All values as flat dotted names (run parameters without prefix)."""
        out: dict[str, Any] = {}
        for part in ("run", *PART_TYPES):
            obj = getattr(self, part)
            prefix = "" if part == "run" else part + "."
            for name, _, value in leaves(obj):
                out[prefix + name] = value
        return out
