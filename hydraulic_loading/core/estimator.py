"""Environment estimator, eq. (34) with ERRATA 11-13, gated on contact (E12).

    F1_hat = K_m_hat (x_p - x_e_hat),    F1_tilde = F1 - F1_hat                         (33)
    K_m_hat' = (1/gamma_3) x_p F1_tilde                                                   (34)
    x_e_hat' = -(1/K_m_hat) ((1/gamma_3) x_p x_e_hat + 1/gamma_4) F1_tilde

With V_m of (35) this gives V_m' = -F1_tilde^2 exactly (37). It is a gradient law on the
regression F_1 = K_m x_p - (K_m x_e): along K_m it has gain x_p^2/gamma_3 (~400 1/s at 0.14 m),
along K_m x_e only 1/gamma_4 = 2 1/s, and the regressor [x_p, -1] barely varies under load, so it
fits the force long before it finds K_m and x_e (E13). The law is false in free space, so it runs
only while the measured force exceeds ``contact_force_threshold``.

Discretisation: (34) is exactly the gradient law K_m_hat' = x_p F1_tilde / gamma_3,
c_hat' = -F1_tilde / gamma_4 on c_hat = K_m_hat x_e_hat. We integrate it in (K_m_hat, c_hat) with
forward Euler and recover x_e_hat = c_hat / K_m_hat. Euler on (K_m_hat, x_e_hat) directly leaves a
second-order term dK dx_e ~ -dt^2 F1_tilde^2 that always has the same sign: measured, it made c_hat
drift away from the truth at ~1e-3 N/s under sine loading, against V_m' <= 0 of (37).
K_m_hat is kept within [stiffness_min, stiffness_max].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .params import EstimatorParams


class EstimatorInputError(ValueError):
    """The estimator was given a non-finite input."""


@dataclass(slots=True)
class EnvironmentEstimate:
    """K_m_hat, x_e_hat and whether the estimator ran this step."""

    stiffness: float
    contact_position: float
    in_contact: bool
    force_error: float  # F1_tilde, N


class EnvironmentEstimator:
    """``step(dt, position, force)`` -> EnvironmentEstimate."""

    def __init__(self, params: EstimatorParams) -> None:
        self.params = params
        self.stiffness = params.initial_stiffness
        self.contact_position = params.initial_contact_position

    def set_params(self, params: EstimatorParams) -> None:
        """New gains and bounds at a step boundary; the estimates are kept (clamped to bounds)."""
        self.params = params
        self.stiffness = min(max(self.stiffness, params.stiffness_min), params.stiffness_max)

    def step(self, dt: float, position: float, force: float) -> EnvironmentEstimate:
        """One update of (34) if in contact; returns the estimate to use at this sample."""
        if not (math.isfinite(position) and math.isfinite(force)):
            raise EstimatorInputError(f"non-finite estimator input: x_p={position!r}, F_1={force!r}")
        p = self.params
        k, xe = self.stiffness, self.contact_position
        f_tilde = force - k * (position - xe)
        in_contact = force > p.contact_force_threshold
        if in_contact:
            c_new = k * xe - dt * f_tilde / p.gamma_4
            k_new = min(max(k + dt * position * f_tilde / p.gamma_3, p.stiffness_min), p.stiffness_max)
            self.stiffness = k_new
            self.contact_position = c_new / k_new
        return EnvironmentEstimate(self.stiffness, self.contact_position, in_contact, f_tilde)
