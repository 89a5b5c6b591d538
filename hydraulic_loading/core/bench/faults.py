"""Fault injection for the bench simulator: one scheduled fault per run (parameters ``fault.*``).

Sensor faults act on the samples the rig publishes (``dropout``: no sample; ``stuck``: the value
at the fault's start; ``spike``: +magnitude on the first sample; ``noise_burst``: Gaussian noise of
std magnitude; ``nan_value``: NaN; ``latency``: samples delayed by magnitude seconds). Plant faults act on
the physics (``supply_loss``: supply pressure x magnitude; ``fracture``: specimen stiffness to 1 %;
``degradation``: specimen stiffness falls by magnitude N/m per second).
"""

from __future__ import annotations

import math
import random
from collections import deque
from dataclasses import replace
from typing import Any

from ..params import SENSOR_FAULTS, FaultParams


class SensorFaults:
    """Applies a sensor fault to (position, force, pressure_a, pressure_b) samples; None means dropout."""

    FIELDS = ("position", "force", "pressure_a", "pressure_b")

    def __init__(self, params: FaultParams) -> None:
        self.params = params
        self._rng = random.Random(params.seed)
        self._stuck: dict[str, float] = {}
        self._spiked = False
        self._queue: deque[tuple[float, Any]] = deque()

    def active(self, t: float) -> bool:
        p = self.params
        return p.kind in SENSOR_FAULTS and p.start <= t < p.start + p.duration

    def apply(self, t: float, sample: Any) -> Any | None:
        p = self.params
        if p.kind == "latency" and p.start <= t:
            self._queue.append((t, sample))
            delay = p.magnitude if t < p.start + p.duration else 0.0
            out = None
            while self._queue and self._queue[0][0] <= t - delay + 1e-12:
                out = self._queue.popleft()[1]
            return out
        if not self.active(t):
            return sample
        if p.kind == "dropout":
            return None
        hit = self.FIELDS if p.signal == "all" else (p.signal,)
        values = {f: getattr(sample, f) for f in self.FIELDS}
        for f in hit:
            if p.kind == "stuck":
                values[f] = self._stuck.setdefault(f, values[f])
            elif p.kind == "spike" and not self._spiked:
                values[f] += p.magnitude
            elif p.kind == "noise_burst":
                values[f] += self._rng.gauss(0.0, p.magnitude)
            elif p.kind == "nan_value":
                values[f] = math.nan
        if p.kind == "spike":
            self._spiked = True
        return replace(sample, **values)


def plant_fault_params(plant: Any, fault: FaultParams, t: float) -> Any:
    """The plant parameters with a plant fault applied at time t (or unchanged)."""
    if fault.kind == "supply_loss" and fault.start <= t < fault.start + fault.duration:
        return replace(plant, supply_pressure=plant.supply_pressure * fault.magnitude)
    if fault.kind == "fracture":  # scheduled: the specimen stiffness steps to 1 % at fault.start
        return replace(plant, stiffness_step_time=min(plant.stiffness_step_time, fault.start),
                       stiffness_step_value=0.01 * plant.specimen_stiffness)
    if fault.kind == "degradation":
        return replace(plant, stiffness_degradation_start=fault.start, stiffness_degradation_rate=fault.magnitude)
    return plant


class PlantFaultSchedule:
    """Switches the plant's parameters as a plant fault begins and ends: ``update(plant, t)``."""

    def __init__(self, base: Any, fault: FaultParams) -> None:
        self.base, self.fault = base, fault
        self._active = False

    def initial(self) -> Any:
        """The parameters to build the plant with (fracture and degradation are scheduled in them)."""
        return plant_fault_params(self.base, self.fault, 0.0) if self.fault.kind in ("fracture", "degradation") else self.base

    def update(self, plant: Any, t: float) -> None:
        f = self.fault
        if f.kind != "supply_loss":
            return
        active = f.start <= t < f.start + f.duration
        if active != self._active:
            self._active = active
            plant.set_params(plant_fault_params(self.base, f, t) if active else self.base)
