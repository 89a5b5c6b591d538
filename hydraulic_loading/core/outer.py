"""Outer loop: position-based impedance control with fixed or variable damping, eqs. (28)-(31), (38)-(39).

    x_r = F_r / K_m_hat + x_e_hat                                    (31)
    F_E = F_r - F_1 = m_d e'' + B_d e' + K_d e,    e = x_c - x_r      (28)
    fixed:     B_d = impedance_damping
    variable:  B_d = B_i + f_x(F_E') B_h exp(-F_E^2 / sigma),  f_x = [|F_E'| > D_max]   (38), (39), E14

The impedance state e is integrated semi-implicitly (damping term implicit), which is stable for
any B_d at any period (B_h/m_d = 4000 1/s would make explicit Euler unstable above 0.5 ms). The raw
position command x_r + e goes to the inner loop's command filter. F_E' is a first-order filtered
difference of F_E (time constant ``error_rate_time_constant``). A change of B_d changes only e'',
so switching damping laws or values live does not step the command.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .estimator import EnvironmentEstimator
from .params import EstimatorParams, OuterParams
from .spectra import LoadSpectrum


class OuterInputError(ValueError):
    """The outer loop was given a non-finite input."""


@dataclass(slots=True)
class OuterOutput:
    """What the outer loop produces at one sample."""

    position_command: float  # raw x_c = x_r + e, m
    reference_position: float  # x_r, m
    force_reference: float  # F_r, N
    force_error: float  # F_E, N
    force_error_rate: float  # F_E', N/s
    damping: float  # B_d in use, N s/m
    stiffness: float  # K_m_hat, N/m
    contact_position: float  # x_e_hat, m
    in_contact: bool


def variable_damping(p: OuterParams, force_error: float, force_error_rate: float) -> float:
    """B_d(t) of eqs. (38)-(39)."""
    if abs(force_error_rate) > p.damping_rate_threshold:
        return p.damping_initial + p.damping_range * math.exp(-force_error * force_error / p.damping_sigma)
    return p.damping_initial


class ImpedanceController:
    """``step(dt, t, position, force)`` -> OuterOutput; owns the environment estimator."""

    def __init__(self, params: OuterParams, estimator: EstimatorParams, spectrum: LoadSpectrum) -> None:
        self.params = params
        self.estimator = EnvironmentEstimator(estimator)
        self.spectrum = spectrum
        self.e = 0.0
        self.e_dot = 0.0
        self._prev_error: float | None = None
        self.error_rate = 0.0

    def set_params(self, params: OuterParams) -> None:
        """New impedance / damping parameters, applied from the next step (state kept: no bump)."""
        self.params = params

    def damping(self, force_error: float, force_error_rate: float) -> float:
        """B_d by the selected law."""
        if self.params.damping_mode == "variable":
            return variable_damping(self.params, force_error, force_error_rate)
        return self.params.impedance_damping

    def step(self, dt: float, t: float, position: float, force: float) -> OuterOutput:
        """One outer-loop step at sample time t with the measured x_p and F_1."""
        if not (math.isfinite(position) and math.isfinite(force)):
            raise OuterInputError(f"non-finite outer-loop input: x_p={position!r}, F_1={force!r}")
        p = self.params
        f_r = self.spectrum.value(t)
        est = self.estimator.step(dt, position, force)
        x_r = f_r / est.stiffness + est.contact_position
        f_e = f_r - force
        if self._prev_error is None:
            self._prev_error = f_e
        raw_rate = (f_e - self._prev_error) / dt
        self._prev_error = f_e
        tau = p.error_rate_time_constant
        self.error_rate += (raw_rate - self.error_rate) * (dt / (tau + dt))
        b_d = self.damping(f_e, self.error_rate)
        m = p.impedance_mass
        self.e_dot = (self.e_dot + dt * (f_e - p.impedance_stiffness * self.e) / m) / (1.0 + dt * b_d / m)
        self.e += dt * self.e_dot
        return OuterOutput(
            x_r + self.e, x_r, f_r, f_e, self.error_rate, b_d, est.stiffness, est.contact_position, est.in_contact
        )
