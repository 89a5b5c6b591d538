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


class RLSEstimator:
    """Recursive least squares on F_1 = K_m (x_p - x_ref) + b, with x_e = x_ref - b / K_m (beyond the paper).

    Centring the regressor at x_ref = x_e_hat(0) keeps the information matrix well conditioned (the
    paper's [x_p, -1] is nearly collinear, E13). Exponential forgetting with memory ``rls_memory``
    tracks slow changes; forgetting pauses while the covariance is at its prior (no excitation), so
    a static load does not wind it up. A prediction error above ``rls_reset_force`` (a sudden
    stiffness change, a fracture; and above six times the estimated force noise) resets the
    covariance, so the next motion re-identifies K_m.
    It reports its own confidence: the standard deviations of K_m_hat and x_e_hat implied by the
    covariance and the residual noise (small only once the load has moved the piston).
    Runs only in contact, like (34).
    """

    def __init__(self, params: EstimatorParams) -> None:
        self.params = params
        self.x_ref = params.initial_contact_position
        self.stiffness = params.initial_stiffness
        self.contact_position = params.initial_contact_position
        self.b = 0.0  # F at x_ref
        self._p0 = (params.rls_stiffness_prior**2, params.rls_force_prior**2)
        self.p = [self._p0[0], 0.0, 0.0, self._p0[1]]
        self.noise_var = params.rls_noise_floor**2
        self.resets = 0
        self._outliers = 0

    def set_params(self, params: EstimatorParams) -> None:
        self.params = params
        self._p0 = (params.rls_stiffness_prior**2, params.rls_force_prior**2)

    def confidence(self) -> tuple[float, float]:
        """(std of K_m_hat in N/m, std of x_e_hat in m) from the covariance and the residual noise."""
        s2 = self.noise_var
        sk = math.sqrt(max(self.p[0], 0.0) * s2)
        sb = math.sqrt(max(self.p[3], 0.0) * s2)
        k = max(self.stiffness, 1e-9)
        return sk, math.hypot(sb / k, self.b * sk / (k * k))

    def step(self, dt: float, position: float, force: float) -> EnvironmentEstimate:
        if not (math.isfinite(position) and math.isfinite(force)):
            raise EstimatorInputError(f"non-finite estimator input: x_p={position!r}, F_1={force!r}")
        p = self.params
        phi0 = position - self.x_ref
        f_hat = self.stiffness * phi0 + self.b
        err = force - f_hat
        in_contact = force > p.contact_force_threshold
        if in_contact:
            big = abs(err) > max(p.rls_reset_force, 6.0 * math.sqrt(self.noise_var))
            self._outliers = self._outliers + 1 if big else 0
            if self._outliers == p.rls_reset_samples:  # a persistent change, not a noisy sample
                self.p = [self._p0[0], 0.0, 0.0, self._p0[1]]
                self.resets += 1
            p00, p01, p10, p11 = self.p
            pp0 = p00 * phi0 + p01  # P phi, phi = (phi0, 1)
            pp1 = p10 * phi0 + p11
            at_prior = p00 >= self._p0[0] * 0.999 or p11 >= self._p0[1] * 0.999
            lam = 1.0 if at_prior else max(0.0, 1.0 - dt / p.rls_memory)
            den = lam + phi0 * pp0 + pp1
            g0, g1 = pp0 / den, pp1 / den
            k_new = self.stiffness + g0 * err
            self.b += g1 * err
            self.p = [(p00 - g0 * pp0) / lam, (p01 - g0 * pp1) / lam, (p10 - g1 * pp0) / lam, (p11 - g1 * pp1) / lam]
            self.stiffness = min(max(k_new, p.stiffness_min), p.stiffness_max)
            self.contact_position = self.x_ref - self.b / self.stiffness
            post = force - (self.stiffness * phi0 + self.b)
            # the force-noise estimate adapts in ~20 ms, so a noise burst raises the reset threshold at once
            self.noise_var += (max(post * post, p.rls_noise_floor**2) - self.noise_var) * min(1.0, dt / 0.02)
        return EnvironmentEstimate(self.stiffness, self.contact_position, in_contact, err)


def make_estimator(params: EstimatorParams, damping_mode: str) -> EnvironmentEstimator | RLSEstimator:
    """The estimator ``params.method`` selects; 'auto': eq. (34) for the paper's laws, RLS otherwise."""
    method = params.method
    if method == "auto":
        method = "gradient" if damping_mode in ("fixed", "variable") else "rls"
    return RLSEstimator(params) if method == "rls" else EnvironmentEstimator(params)
