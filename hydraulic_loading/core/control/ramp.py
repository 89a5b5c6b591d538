"""Bumpless parameter changes: float fields move linearly to their new values over a ramp time."""

from __future__ import annotations

import math
from typing import Any

from ..schema import get_leaf, leaves, replace_leaves


class ParameterRamp:
    """From dataclass ``start`` to ``target`` in ``duration`` s; non-float fields (and a change from or to
    inf, e.g. a static valve model) switch at once.

    ``step(dt)`` returns the parameter set to use for the next control period and sets ``done``
    once the target is reached.
    """

    def __init__(self, start: Any, target: Any, duration: float) -> None:
        self.start, self.target, self.duration = start, target, duration
        self.elapsed = 0.0
        self._floats = [
            name for name, _, value in leaves(target)
            if isinstance(value, float) and get_leaf(start, name) != value
            and math.isfinite(value) and math.isfinite(get_leaf(start, name))
        ]
        self.done = duration <= 0.0 or not self._floats

    def step(self, dt: float) -> Any:
        if self.done:
            return self.target
        self.elapsed += dt
        a = min(1.0, self.elapsed / self.duration)
        if a >= 1.0:
            self.done = True
            return self.target
        mixed = {n: (1 - a) * get_leaf(self.start, n) + a * get_leaf(self.target, n) for n in self._floats}
        return replace_leaves(self.target, mixed)


class StagedChanges:
    """Accepted parameter sets applied at step boundaries: ``stage(part, target, ramp_time)`` queues one, ``step(dt)``
    returns the (part, parameter set) pairs to apply before the next period (numeric fields ramp from what is in
    force, a change during a ramp starts from where the ramp is)."""

    def __init__(self, applied: dict[str, Any]) -> None:
        self.applied = dict(applied)
        self.ramps: dict[str, ParameterRamp] = {}

    def stage(self, part: str, target: Any, ramp_time: float) -> None:
        current = self.ramps[part].step(0.0) if part in self.ramps else self.applied.get(part, target)
        self.ramps[part] = ParameterRamp(current, target, ramp_time)

    def step(self, dt: float) -> list[tuple[str, Any]]:
        out = []
        for part in list(self.ramps):
            ramp = self.ramps[part]
            obj = ramp.step(dt)
            self.applied[part] = obj
            out.append((part, obj))
            if ramp.done:
                del self.ramps[part]
        return out
