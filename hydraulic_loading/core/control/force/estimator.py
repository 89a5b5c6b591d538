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

from ...params import EstimatorParams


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

    def step(self, dt: float, position: float, force: float, in_contact: bool | None = None,
             noise: float | None = None) -> EnvironmentEstimate:
        """One update of (34) if in contact (``in_contact``, default: force above the threshold, E12);
        returns the estimate to use at this sample."""
        if not (math.isfinite(position) and math.isfinite(force)):
            raise EstimatorInputError(f"non-finite estimator input: x_p={position!r}, F_1={force!r}")
        p = self.params
        k, xe = self.stiffness, self.contact_position
        f_tilde = force - k * (position - xe)
        if in_contact is None:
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
    tracks slow changes; it pauses while the covariance is at its prior and while K_m_hat's std exceeds
    ``rls_drift_limit`` of it (bounded covariance), so a static load does not wind it up.
    Noise-aware (issue 10), with sigma = the measured load-cell noise (the tare's sigma_F, or the
    residual's, floored by ``rls_noise_floor``):
    - change detection on the innovation smoothed over ``rls_change_time``: beyond ``rls_change_sigmas``
      of its own noise (and ``rls_reset_force``), at most once per ``rls_refractory``, it resets the
      covariance to the physical prior P0 = diag(rls_stiffness_prior^2, rls_force_prior^2) (absolute units);
    - confidence: the standard deviations of K_m_hat and x_e_hat from the covariance and sigma; K_m_hat is
      given out only while its std is below ``rls_confidence`` of it; until then the last confident value
      is held and only x_e_hat is re-fitted to the current force, x_e = x_p - F1_hat(x_p) / K_held.
    Runs only in contact, like (34).
    """

    def __init__(self, params: EstimatorParams) -> None:
        self.params = params
        self.x_ref = params.initial_contact_position
        self.k_fit = params.initial_stiffness  # the RLS's own K_m
        self.stiffness = params.initial_stiffness  # what is given out (held while not confident)
        self.contact_position = params.initial_contact_position
        self.b = 0.0  # F at x_ref
        self.noise_var = params.rls_noise_floor**2
        self.sigma = params.rls_noise_floor
        self.set_params(params)
        self.p = list(self._p0)
        self.resets = 0
        self.confident = False
        self._innovation = 0.0
        self._since_reset = 0.0  # first contact counts as a reset: its identification is not a change
        self._last_post = 0.0

    def set_params(self, params: EstimatorParams) -> None:
        self.params = params
        self._p0 = (params.rls_stiffness_prior**2, 0.0, 0.0, params.rls_force_prior**2)  # the prior covariance of (K_m, b)

    def confidence(self) -> tuple[float, float]:
        """(std of K_m_hat in N/m, std of x_e_hat in m) from the covariance."""
        sk = math.sqrt(max(self.p[0], 0.0))
        sb = math.sqrt(max(self.p[3], 0.0))
        k = max(self.k_fit, 1e-9)
        return sk, math.hypot(sb / k, self.b * sk / (k * k))

    def step(self, dt: float, position: float, force: float, in_contact: bool | None = None,
             noise: float | None = None) -> EnvironmentEstimate:
        if not (math.isfinite(position) and math.isfinite(force)):
            raise EstimatorInputError(f"non-finite estimator input: x_p={position!r}, F_1={force!r}")
        p = self.params
        phi0 = position - self.x_ref
        err = force - (self.k_fit * phi0 + self.b)
        if in_contact is None:
            in_contact = force > p.contact_force_threshold
        if in_contact:
            # the measured noise (tare), raised at once by a noise burst: the residual's white part, estimated from
            # its sample-to-sample change (a model error is smooth and does not count, so it cannot stall the fit)
            self.sigma = sigma = max(noise or 0.0, p.rls_noise_floor, math.sqrt(self.noise_var))
            a = min(1.0, dt / p.rls_change_time)
            self._innovation += a * (err - self._innovation)
            self._since_reset += dt
            level = max(p.rls_reset_force, p.rls_change_sigmas * sigma * math.sqrt(a / (2.0 - a)))
            p0 = self._p0
            at_prior = self.p[0] >= p0[0] * 0.999 and self.p[3] >= p0[3] * 0.999  # nothing learnt yet to forget
            if abs(self._innovation) > level and self._since_reset >= p.rls_refractory and not at_prior:
                self.p = list(p0)  # a change: re-identify from the physical prior
                self.resets += 1
                self.confident = False
                self._innovation, self._since_reset = 0.0, 0.0
            p00, p01, p10, p11 = self.p
            pp0 = p00 * phi0 + p01  # P phi, phi = (phi0, 1)
            pp1 = p10 * phi0 + p11
            at_prior = p00 >= p0[0] * 0.999 or p11 >= p0[3] * 0.999
            wound_up = p00 > (p.rls_drift_limit * self.k_fit) ** 2
            lam = 1.0 if at_prior or wound_up else max(0.0, 1.0 - dt / p.rls_memory)
            den = lam * sigma * sigma + phi0 * pp0 + pp1  # covariance in absolute units, measurement noise sigma^2
            g0, g1 = pp0 / den, pp1 / den
            self.k_fit = min(max(self.k_fit + g0 * err, p.stiffness_min), p.stiffness_max)
            self.b += g1 * err
            # covariance in Joseph form, P+ = [(I - g phi') P (I - g phi')' + lam sigma^2 g g'] / lam: the same as
            # (P - g phi' P) / lam in exact arithmetic, but a sum of positive semi-definite terms, so rounding cannot
            # make it indefinite (the short form did, K_m_hat and b being strongly correlated: p00 < 0 at R0.5 in a
            # sine, the gain's sign flipped and K_m_hat ran away until the change detection fired)
            a00, a10 = 1.0 - g0 * phi0, -g1 * phi0
            a11 = 1.0 - g1
            m00, m01 = a00 * p00 - g0 * p10, a00 * p01 - g0 * p11
            m10, m11 = a10 * p00 + a11 * p10, a10 * p01 + a11 * p11
            r = lam * sigma * sigma
            q00 = m00 * a00 - m01 * g0 + r * g0 * g0
            q01 = 0.5 * (m00 * a10 + m01 * a11 + m10 * a00 - m11 * g0) + r * g0 * g1
            q11 = m10 * a10 + m11 * a11 + r * g1 * g1
            self.p = [q00 / lam, q01 / lam, q01 / lam, q11 / lam]
            post = force - (self.k_fit * phi0 + self.b)
            d = post - self._last_post
            self._last_post = post
            self.noise_var += (max(0.5 * d * d, p.rls_noise_floor**2) - self.noise_var) * min(1.0, dt / 0.02)
            p00, p01, p10, p11 = self.p
            if not math.isfinite(p00 + p01 + p10 + p11 + self.k_fit + self.b):  # a NaN or inf anywhere (one test)
                self.k_fit, self.b = self.stiffness, force - self.stiffness * phi0  # numerical failure: restart
                self.p = list(p0)
            self.confident = math.sqrt(max(self.p[0], 0.0)) <= p.rls_confidence * self.k_fit
            if self.confident:
                self.stiffness = self.k_fit
                self.contact_position = self.x_ref - self.b / self.k_fit
            else:  # hold K_m_hat, re-fit only x_e_hat to the force the RLS predicts here
                self.contact_position = position - (self.k_fit * phi0 + self.b) / self.stiffness
        return EnvironmentEstimate(self.stiffness, self.contact_position, in_contact, err)


def make_estimator(params: EstimatorParams, auto: str) -> EnvironmentEstimator | RLSEstimator:
    """The estimator ``params.method`` names; 'auto' means ``auto`` (the damping law's own: eq. (34) for the
    paper's laws, RLS for scheduled, core.control.force.damping)."""
    method = auto if params.method == "auto" else params.method
    return RLSEstimator(params) if method == "rls" else EnvironmentEstimator(params)
