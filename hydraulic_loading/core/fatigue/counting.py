"""Rainflow counting (ASTM E1049, with the ``rainflow`` library) and Palmgren–Miner damage against a Basquin S–N
curve."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import rainflow


@dataclass(frozen=True)
class Cycle:
    """One rainflow cycle: force ``range`` and ``mean`` [N], ``count`` 1.0 (full) or 0.5 (half, the residue)."""

    range: float
    mean: float
    count: float


def rainflow_cycles(turning_points: list[float] | np.ndarray) -> list[Cycle]:
    """Rainflow cycles of a sequence of turning points (ASTM E1049-85 5.4.4, by ``rainflow.extract_cycles``)."""
    pts = [float(v) for v in turning_points]
    if len(pts) < 2:
        return []
    return [Cycle(float(r), float(m), float(c)) for r, m, c, _, _ in rainflow.extract_cycles(pts)]


def cycle_count(cycles: list[Cycle]) -> float:
    """Full cycles counted (half cycles count 0.5)."""
    return float(sum(c.count for c in cycles))


@dataclass(frozen=True)
class BasquinCurve:
    """Basquin's S–N curve in force terms: F_a = F_f' (2 N_f)^b, F_a the force amplitude [N], F_f' the fatigue
    strength coefficient [N] (``strength_coefficient``), b < 0 the fatigue strength exponent (``exponent``)."""

    strength_coefficient: float
    exponent: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.strength_coefficient) and self.strength_coefficient > 0.0):
            raise ValueError(f"the S-N curve's strength coefficient must be a positive force in N "
                             f"(got {self.strength_coefficient!r})")
        if not (math.isfinite(self.exponent) and self.exponent < 0.0):
            raise ValueError(f"the S-N curve's exponent b must be negative (e.g. -0.1; got {self.exponent!r})")

    def cycles_to_failure(self, amplitude: float) -> float:
        """N_f = (F_a / F_f')^(1/b) / 2; infinite for a zero amplitude."""
        if amplitude <= 0.0:
            return math.inf
        return 0.5 * (amplitude / self.strength_coefficient) ** (1.0 / self.exponent)

    @classmethod
    def parse(cls, text: str) -> BasquinCurve:
        """``"F_f,b"``, e.g. ``"20000,-0.1"``."""
        parts = text.split(",")
        try:
            if len(parts) != 2:
                raise ValueError
            coefficient, exponent = float(parts[0]), float(parts[1])
        except ValueError:
            raise ValueError(f"an S-N curve is 'F_f,b' (strength coefficient in N, exponent), e.g. '20000,-0.1' "
                             f"(got {text!r})") from None
        return cls(coefficient, exponent)


def miner_damage(cycles: list[Cycle], curve: BasquinCurve) -> float:
    """Palmgren–Miner damage D = sum n_i / N_f(F_a,i), F_a = range / 2 (no mean-stress correction)."""
    return float(sum(c.count / curve.cycles_to_failure(0.5 * c.range) for c in cycles))
