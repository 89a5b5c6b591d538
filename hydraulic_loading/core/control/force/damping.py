"""The paper's damping laws (core.control.force.paper), one object each, chosen by name (``outer.damping_mode``).

    fixed      B_d = impedance.damping                                             eq. (28)
    variable   B_d = B_i + f_x(F_E') B_h exp(-F_E^2 / sigma), f_x = [|F_E'| > D_max]  eqs. (38)-(39), E14;
               the documented fix: F_E' filtered and thresholded in units of its own noise
               (``variable.rate_sigmas``; 0 = the paper's law as published)

Each says which parameter the damping floor (core.validation.stability) checks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ...schema import get_leaf

if TYPE_CHECKING:
    from ...params import OuterParams


def rate_noise(sigma: float, dt: float, tau: float) -> float:
    """Standard deviation of the filtered derivative of white force noise sigma: y_k = y_k-1 +
    a ((n_k - n_k-1) / dt - y_k-1), a = dt / (tau + dt), has variance sigma^2 a^2 / dt^2 * 2 / (2 - a)."""
    a = dt / (tau + dt)
    return sigma * a / dt * math.sqrt(2.0 / (2.0 - a))


@dataclass(frozen=True)
class DampingLaw:
    """The fixed law (the base: B_d constant)."""

    name: str = "fixed"
    floor_parameter: str = "impedance.damping"  # the B_d the damping-ratio floor checks

    def floor_value(self, p: OuterParams) -> float:
        return float(get_leaf(p, self.floor_parameter))

    def rate_filter(self, p: OuterParams, sigma: float, dt: float) -> tuple[float, float]:
        """(time constant of the filtered F_E', switching threshold beyond D_max) for force noise sigma."""
        return p.error_rate_time_constant, 0.0

    def damping(self, p: OuterParams, force_error: float, force_error_rate: float, rate_threshold: float) -> float:
        """B_d at this sample."""
        return p.impedance.damping


@dataclass(frozen=True)
class VariableDamping(DampingLaw):
    name: str = "variable"
    floor_parameter: str = "variable.initial"

    def rate_filter(self, p: OuterParams, sigma: float, dt: float) -> tuple[float, float]:
        """Documented fix of (39): filter F_E' slowly enough that its noise stays variable.rate_sigmas below D_max
        (sigma_F' ~ sigma_F / tau), and never switch on less than that many sigmas of it."""
        tau = p.error_rate_time_constant
        if not (p.variable.rate_sigmas > 0.0 and p.variable.rate_threshold > 0.0):
            return tau, 0.0  # the paper's law as published
        tau = max(tau, p.variable.rate_sigmas * sigma / p.variable.rate_threshold)
        return tau, p.variable.rate_sigmas * rate_noise(sigma, dt, tau)

    def damping(self, p: OuterParams, force_error: float, force_error_rate: float, rate_threshold: float) -> float:
        """B_d(t) of eqs. (38)-(39); the switch needs |F_E'| above D_max and above ``rate_threshold``."""
        if abs(force_error_rate) > max(p.variable.rate_threshold, rate_threshold):
            return p.variable.initial + p.variable.range * math.exp(-force_error * force_error / p.variable.sigma)
        return p.variable.initial


DAMPING_LAWS: dict[str, DampingLaw] = {law.name: law for law in (DampingLaw(), VariableDamping())}


def damping_law(name: str) -> DampingLaw:
    """The law registered under ``name`` (outer.damping_mode's choices are these names)."""
    return DAMPING_LAWS[name]
