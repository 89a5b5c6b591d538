"""What a procedure measures of the specimen: reversals of the measured force, their rainflow count and damage, and
the stiffness per cycle (the slope of the measured force over the measured position) against its reference."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Protocol

from ...fatigue import BasquinCurve, ReversalDetector, StreamingRainflow
from .spec import StiffnessReference

GATE_SIGMAS = 12.0  # reversal gate in units of the load cell's measured noise (as core.analysis.fatigue)


class _Sample(Protocol):
    time: float
    force: float
    position: float
    in_contact: bool


@dataclass
class MeasuredCycles:
    """Reversals of the measured F_1 (a gate of GATE_SIGMAS x the load cell's noise), their streaming rainflow
    count and Miner damage, and each programme cycle's stiffness against the reference (the mean over
    ``reference.cycles`` cycles after the first ``reference.skip``).

    A cycle's stiffness is the least-squares slope of F_1 over x_p of its samples in contact (the regression modulus
    of a fatigue lab's per-cycle record): it has no estimator lag, and the position sensor's noise biases it by
    only var(noise) / var(x_p) (1e-8 for R1 at a 17 mm stroke).
    """

    curve: BasquinCurve | None
    reference_cycles: StiffnessReference
    detector: ReversalDetector | None = None
    rainflow: StreamingRainflow = field(init=False)
    reversals: int = 0
    step_reversals: int = 0
    _sums: list[float] = field(default_factory=lambda: [0.0] * 5)  # n, sum x, sum F, sum x^2, sum x F
    seen: int = 0
    _ref_sum: float = 0.0
    _ref_n: int = 0
    reference: float | None = None
    last_mean: float | None = None
    last_drop: float | None = None  # set at each cycle once there is a reference; the end condition takes it
    peak: float = -math.inf  # the measured force's highest and lowest over the running cycle
    valley: float = math.inf

    def __post_init__(self) -> None:
        self.rainflow = StreamingRainflow(self.curve)

    def start(self, noise: float, scale: float, gate: float | None = None) -> None:
        """The programme starts: the gate from the load cell's noise measured so far (a floor of 1e-6 of the
        programme's largest force where there is none), or ``gate`` (a resumed test keeps its own)."""
        self.detector = ReversalDetector(gate if gate is not None else max(GATE_SIGMAS * noise, 1e-6 * scale, 1e-9))

    def sample(self, s: _Sample, in_cycle: bool) -> None:
        """One sample: a reversal it confirms; its stiffness estimate toward the cycle's mean when ``in_cycle``."""
        rev = None if self.detector is None else self.detector.step(s.time, s.force)
        if rev is not None:
            self.reversals += 1
            self.step_reversals += 1
            self.rainflow.add(rev.value)
        if in_cycle:
            self.peak, self.valley = max(self.peak, s.force), min(self.valley, s.force)
        if in_cycle and s.in_contact:
            x, f, m = s.position, s.force, self._sums
            m[0] += 1.0
            m[1] += x
            m[2] += f
            m[3] += x * x
            m[4] += x * f

    def cycle_done(self) -> tuple[float, float, float]:
        """A full-amplitude programme cycle ended: its stiffness, the reference, the drop below it; returns the
        cycle's (peak, valley, stiffness) (stiffness 0 without samples in contact)."""
        n, sx, sf, sxx, sxf = self._sums
        peak, valley, stiffness = self.peak, self.valley, 0.0
        self.peak, self.valley = -math.inf, math.inf
        var = sxx - sx * sx / n if n > 2 else 0.0
        if var > 0.0:
            mean = stiffness = (sxf - sx * sf / n) / var
            self.seen += 1
            self.last_mean = mean
            ref = self.reference_cycles
            if self.reference is None and self.seen > ref.skip:
                self._ref_sum += mean
                self._ref_n += 1
                if self._ref_n >= ref.cycles:
                    self.reference = self._ref_sum / self._ref_n
            if self.reference is not None and self.reference > 0.0:
                self.last_drop = (1.0 - mean / self.reference) * 100.0
        self._sums = [0.0] * 5
        return peak, valley, stiffness

    @property
    def damage(self) -> float:
        return self.rainflow.damage

    def status(self) -> dict[str, Any]:
        drop = None if self.reference is None or self.last_mean is None else \
            (1.0 - self.last_mean / self.reference) * 100.0
        return {"measured_cycles": self.rainflow.cycles, "reversals": self.reversals,
                "damage": self.rainflow.damage if self.curve is not None else None,
                "stiffness_reference_n_per_m": self.reference, "stiffness_drop_pct": drop}
