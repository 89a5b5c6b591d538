"""The scheduled force law (ours, beyond the paper; docs/results.md "Beating the paper").

The impedance is scheduled from the estimated stiffness for a chosen damping ratio, m_d = K_m_hat / w_i^2,
B_d = 2 zeta K_m_hat / w_i, and acts on the force error the environment model does not explain,
F1_hat(x_p) - F_1 - K_m_hat e (in contact only): whatever the estimate, the steady state has F_1 = F_r, and a force
error that only reflects the position loop catching up (the approach, a step) is not integrated, so nothing winds
up. The error dynamics s^2 + 2 zeta w_i s + w_i^2 are the same on every specimen. On top of x_r + e:

- a conditional integral of F_E (in contact, |F_E| within the band) for the position loop's steady error;
- the cyclic compensation of a sine programme (core.control.force.harmonic);
- in a static hold (core.control.force.phases) the impedance and the integral slowed by ``hold.bandwidth_scale``,
  and a tracking integral of the piston's deviation from its target on the LVDT;
- a trapezoidal approach profile: the command moves no faster than ``approach_speed`` (``loading_speed`` in
  contact) and brakes at ``approach_deceleration`` near its target (the command filter rounds its corners, so the
  first contact does not overshoot); a load asked for but no contact yet where the estimate expected it keeps the
  command approaching;
- with the programme known, x_r's derivatives F_r^(i) / K_m_hat and e's own fed forward to the command filter.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, ClassVar

from .harmonic import HarmonicCompensator
from .law import ImpedanceState, LawInput, OuterOutput

if TYPE_CHECKING:
    from ...params import OuterParams


def scheduled_bandwidths(p: OuterParams, scale: float) -> tuple[float, float]:
    """The (impedance, force-integral) bandwidths in rad/s at noise scale ``scale`` (min(1, noise_reference /
    sigma_F); 1 with a quiet load cell): the impedance falls as the scale, the integral as its square and never
    above the impedance it corrects."""
    w = p.scheduled.bandwidth * scale
    return w, min(p.scheduled.integral_bandwidth * scale * scale, w)


def settle_band(p: OuterParams, force_noise: float) -> float:
    """The band |F_E| settles in for the integral and a static hold: hold.band, at least 4 sigma_F."""
    return max(p.hold.band, 4.0 * force_noise)


class ScheduledImpedance:
    """``outer.damping_mode`` scheduled; recursive least squares is what ``estimator.method`` auto means."""

    name: ClassVar[str] = "scheduled"
    estimator = "rls"
    reference_feedforward = True
    approach_guard = False  # it shapes its own approach

    def __init__(self, params: OuterParams) -> None:
        self.params = params
        self.command: float | None = None  # the speed-limited raw command, m
        self.integral = 0.0  # integral correction of the command, m
        self.tracking = 0.0  # the tracking integral's correction of the command (a static hold), m
        self.reference_seen: float | None = None  # F_r through the load cell's modelled bandwidth, N
        self.cyclic = HarmonicCompensator(params.harmonic.count, params.harmonic.gain, params.harmonic.tracking_gain,
                                          params.harmonic.adaptive_floor)

    def set_params(self, params: OuterParams) -> None:
        self.params = params
        self.cyclic.set_params(params.harmonic.count, params.harmonic.gain, params.harmonic.tracking_gain,
                               params.harmonic.adaptive_floor)

    def resume(self) -> None:
        """The law continues from its own speed-limited command."""

    def back_calculate(self, dt: float, command: float, previous: float, reference_position: float,
                       impedance: ImpedanceState) -> None:
        self.command = command

    def step(self, x: LawInput, impedance: ImpedanceState) -> OuterOutput:
        p, dt, est, sigma, force = self.params, x.dt, x.estimate, x.force_noise, x.force
        f_r, f1, f2, f3 = x.reference
        k = est.stiffness
        x_r = f_r / k + est.contact_position
        f_e = f_r - force
        impedance.filter_rate(dt, f_e, p.error_rate_time_constant)
        # noise-scheduled bandwidths: above noise_reference of measured load-cell noise the impedance bandwidth
        # falls as 1/sigma_F and the integral's as 1/sigma_F^2, so the noise they pass to the true force stays
        # bounded; the integral is never faster than the impedance it corrects
        scale = min(1.0, p.scheduled.noise_reference / sigma) if sigma > 0.0 else 1.0
        w, w_int = scheduled_bandwidths(p, scale)
        phase = x.phase
        if phase.static_before:  # a static programme: the load-cell loops average its noise over longer
            w, w_int = w * p.hold.bandwidth_scale, w_int * p.hold.bandwidth_scale
        zeta = p.scheduled.damping_ratio
        m_d, b_d = k / (w * w), 2.0 * zeta * k / w
        if self.command is None:
            self.command = x.position
        integrating = est.in_contact and abs(f_e) < settle_band(p, sigma)
        if integrating:  # what the model error term cannot see: the position loop's own steady error
            self.integral += dt * w_int * f_e / k
        # cyclic compensation (a sine programme known in advance: a reference streamed live has no phase)
        cyc = x.programme.cyclic(x.t) if not x.unloading and p.reference_feedforward else None
        seen = f_r if self.reference_seen is None or not math.isfinite(p.scheduled.force_sensor_bandwidth) else \
            self.reference_seen + (1.0 - math.exp(-2.0 * math.pi * p.scheduled.force_sensor_bandwidth * dt)) * (
                f_r - self.reference_seen)
        self.reference_seen = seen  # the reading a perfect F_r would give: the same lag as F_1's
        c0, c1, c2, c3 = self.cyclic.step(dt, cyc, seen - force, integrating, w_int if integrating else 0.0, sigma)
        x_c = self.integral + c0 / k  # the corrections on top of the model's x_r and the impedance's e
        if phase.settled_before and phase.still and p.hold.tracking_bandwidth > 0.0:
            # tracking integral: i' = w_x (x_t - x_p), x_t the target without it, so i follows the position loop's
            # slow deficit (the flow disturbance) on the LVDT; only in a hold, where the target is still
            self.tracking += dt * p.hold.tracking_bandwidth * (x_r + impedance.e + x_c - x.position)
        x_c += self.tracking
        target = x_r + impedance.e + x_c
        if not est.in_contact and f_r > x.contact_level:
            # no contact yet where the estimate put it: keep approaching (beyond the braking distance)
            target = max(target, self.command + p.scheduled.approach_speed**2 / (2.0 * p.scheduled.approach_deceleration)
                         + p.scheduled.approach_speed * dt)
        f1 += c1
        f2 += c2
        f3 += c3
        smooth = f1 / k + impedance.e_dot  # velocity of the target's smooth part (fed forward)
        pred = self.command + smooth * dt
        delta = target - pred
        # approach-speed shaping: trapezoidal profile, at most approach_speed, braking at approach_deceleration
        top = p.scheduled.approach_speed if not est.in_contact else min(p.scheduled.approach_speed, p.scheduled.loading_speed)
        v_lim = min(top - min(abs(smooth), top), math.sqrt(2.0 * p.scheduled.approach_deceleration * abs(delta)))
        limited = abs(delta) > v_lim * dt
        e_ddot = 0.0
        if est.in_contact:
            # m_d e'' + B_d e' + K_m_hat e = F_E - K_m_hat (x_r - x_p) = F1_hat(x_p) - F_1: e answers the force
            # error the model does not explain, not the position loop still catching up (no windup)
            f_model = k * (x.position - est.contact_position) - force - k * impedance.e
            impedance.e_dot = (impedance.e_dot + dt * f_model / m_d) / (1.0 + dt * b_d / m_d)
            impedance.e += dt * impedance.e_dot
            e_ddot = (f_model - b_d * impedance.e_dot) / m_d
            target = x_r + impedance.e + x_c
            smooth = f1 / k + impedance.e_dot
            pred = self.command + smooth * dt
            delta = target - pred
        if limited:
            # the profile itself is not fed forward: the command filter rounds its corners, so the stop stays
            # monotone (feeding its velocity forward was measured to triple the overshoot)
            self.command = pred + (v_lim * dt if delta > 0 else -v_lim * dt)
            ff = (smooth, 0.0, 0.0)
        else:
            self.command = target
            ff = (smooth, f2 / k + e_ddot, f3 / k)
        return OuterOutput(self.command, x_r, f_r, f_e, impedance.error_rate, b_d, k, est.contact_position,
                           est.in_contact, ff)
