"""A test procedure as data: steps (ramp, dwell, cycles, playout), each with end conditions and an action on each."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ...fatigue import BasquinCurve
from ..spectra.playback import CsvPlayback

STEP_KINDS = ("ramp", "dwell", "cycles", "playout")
WAVEFORMS = ("sine", "triangle", "haversine")
# end conditions: name -> what its value is
CONDITIONS = {
    "cycles": "full-amplitude cycles of this step (taper cycles not counted)",
    "time": "programme time in this step, s",
    "force_above": "measured force at or above this, N",
    "force_below": "measured force at or below this, N",
    "position_above": "piston position at or above this, m",
    "position_below": "piston position at or below this, m",
    "stiffness_drop_pct": "a cycle's mean estimated stiffness this many % below the procedure's stiffness reference",
    "damage": "Miner damage of the measured force so far (needs sn_curve)",
    "operator": "an operator's request to end the step (value: true)",
}
ACTIONS = ("next", "hold", "unload", "stop")


@dataclass(frozen=True)
class EndCondition:
    """``kind`` (one of CONDITIONS) reaching ``value`` ends the step with ``action`` (one of ACTIONS)."""

    kind: str
    value: float
    action: str = "next"

    def describe(self) -> str:
        return "operator request" if self.kind == "operator" else f"{self.kind} {self.value:g}"


@dataclass(frozen=True)
class Step:
    """One step. ``ramp``: from the present F_r to ``level`` in ``duration`` s. ``dwell``: hold ``level`` (NaN: the
    present F_r) for ``duration`` s (0: until an end condition). ``cycles``: ``waveform`` about ``mean`` with
    ``amplitude`` at ``frequency``, ``taper_in`` cycles growing to the amplitude, ``count`` full cycles (0: until an
    end condition), ``taper_out`` cycles back to the mean. ``playout``: the ``history`` (a CSV), ``repeat`` times."""

    name: str
    kind: str
    level: float = math.nan
    duration: float = 0.0
    waveform: str = "sine"
    mean: float = 0.0
    amplitude: float = 0.0
    frequency: float = 1.0
    count: int = 0
    taper_in: int = 0
    taper_out: int = 0
    history: CsvPlayback | None = None
    repeat: int = 1
    end: tuple[EndCondition, ...] = ()

    @property
    def total_cycles(self) -> int:
        """Cycles of a counted cycles step, tapers included (0: it runs until an end condition)."""
        return self.taper_in + self.count + self.taper_out if self.count else 0

    def bounds(self, start: float) -> tuple[float, float]:
        """The lowest and highest F_r of this step when it starts at ``start``."""
        if self.kind == "cycles":
            a = abs(self.amplitude)
            lo, hi = (self.mean - a, self.mean + a)
            return min(lo, start), max(hi, start)
        if self.kind == "playout" and self.history is not None:
            return min(self.history.forces), max(self.history.forces)
        level = start if math.isnan(self.level) else self.level
        return min(level, start), max(level, start)

    def start_level(self, start: float) -> float:
        """F_r at the step's first sample when the step before ended at ``start``."""
        if self.kind == "cycles":
            return self.mean - abs(self.amplitude) if self.waveform == "haversine" and not self.taper_in else self.mean
        if self.kind == "playout" and self.history is not None:
            return self.history.forces[0]
        return start if math.isnan(self.level) or self.kind == "ramp" else self.level

    def end_level(self, start: float) -> float:
        """F_r at the step's natural end."""
        if self.kind == "cycles":
            return self.mean - abs(self.amplitude) if self.waveform == "haversine" and not self.taper_out \
                else self.mean
        if self.kind == "playout" and self.history is not None:
            return self.history.forces[-1]
        return start if math.isnan(self.level) else self.level


@dataclass(frozen=True)
class StiffnessReference:
    """The specimen's stiffness reference: the mean of the per-cycle stiffness over ``cycles`` full cycles after the
    first ``skip`` (as fatigue standards define failure against a stable reference)."""

    skip: int = 10
    cycles: int = 50


@dataclass(frozen=True)
class Procedure:
    """Steps run in order; ``end`` conditions hold in every step; ``parameters`` are the rig's settings for it."""

    name: str
    steps: tuple[Step, ...]
    end: tuple[EndCondition, ...] = ()
    sn_curve: BasquinCurve | None = None
    stiffness_reference: StiffnessReference = StiffnessReference()
    unload_rate: float = 5000.0  # N/s: an ``unload`` action ramps F_r to zero this fast
    return_rate: float = 2000.0  # N/s: after a hold or an unload F_r returns to the programme this fast
    max_duration: float = 3600.0  # s: the run's length if the command line gives none
    peak_valley_gain: float = 0.0  # per-cycle gain of peak/valley compensation of cycles steps (0: off)
    parameters: dict[str, object] = field(default_factory=dict)
    source: str = ""

    def bounds(self) -> tuple[float, float]:
        """The lowest and highest F_r of the whole procedure (it starts from 0 N)."""
        level, lo, hi = 0.0, 0.0, 0.0
        for step in self.steps:
            a, b = step.bounds(level)
            lo, hi = min(lo, a), max(hi, b)
            level = step.end_level(level)
        return lo, hi
