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

``scheduled`` (ours, beyond the paper; docs/results.md "Beating the paper"): the impedance is scheduled
from the estimated stiffness for a chosen damping ratio, m_d = K_m_hat / w_i^2,
B_d = 2 zeta K_m_hat / w_i, and it acts on the force error the environment model does not explain,
F1_hat(x_p) - F_1 - K_m_hat e (in contact only): whatever the estimate, the steady state has
F_1 = F_r, and a force error that only reflects the position loop catching up (the approach, a
step) is not integrated, so nothing winds up. The error dynamics s^2 + 2 zeta w_i s + w_i^2 are the
same on every specimen. The command moves no faster than ``approach_speed`` (``loading_speed`` in
contact, where the load pressure leaves the valve less pressure drop) and brakes at
``approach_deceleration`` near its target (a trapezoidal profile whose corners the command filter
rounds, so the first contact does not overshoot); a load asked for but no contact yet where the
estimate expected it keeps the command approaching; and when the load programme is known, x_r's
derivatives F_r^(i) / K_m_hat and e's own are fed forward to the command filter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ...params import EstimatorParams, OuterParams, SafetyAction, SafetyParams
from ..spectra import LoadSpectrum
from .approach import ApproachGuard, ApproachLimits
from .contact import ContactDetector
from .damping import damping_law
from .estimator import make_estimator
from .harmonic import HarmonicCompensator
from .tare import LoadCellTare

# readings the tare takes before its sigma_F alone sets the contact level: sigma_F then has a relative error of
# about 1 / sqrt(2 (n - 1)) = 14 %, so the level, 5 sigma_F, is at least 3.5 true sigma with 95 % confidence
# (R1, 200 seeds: 4 froze the tare within 5 samples on a false contact, sigma_F 0-0.2 N for the whole run)
TARE_MIN_SAMPLES = 25
TARE_GROSS = 4.0  # meanwhile a reading beyond this many contact levels is no free-space reading (an overload)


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
    feedforward: tuple[float, float, float] = (0.0, 0.0, 0.0)  # r1, r2, r3: derivatives fed to the command filter
    force: float = 0.0  # the tared F_1 the loop used, N
    force_noise: float = 0.0  # sigma_F measured by the tare, N


class ImpedanceController:
    """``step(dt, t, position, force)`` -> OuterOutput; owns the environment estimator."""

    def __init__(self, params: OuterParams, estimator: EstimatorParams, spectrum: LoadSpectrum) -> None:
        self.params = params
        self.law = damping_law(params.damping_mode)  # chosen once here (and on a change of damping_mode)
        self.estimator = make_estimator(estimator, self.law.estimator)
        self.tare = LoadCellTare(params.tare_time, params.force_noise_floor)
        self.contact = ContactDetector(estimator.contact_force_threshold, estimator.contact_sigmas,
                                       estimator.contact_persistence)
        self._rate_threshold = 0.0  # variable law: D_max in units of the derivative's noise (set per step)
        self.spectrum = spectrum
        self.e = 0.0
        self.e_dot = 0.0
        self._prev_error: float | None = None
        self.error_rate = 0.0
        self._command: float | None = None  # scheduled: the speed-limited raw command
        self.action: str = SafetyAction.NONE  # the safety action in force (core.control.safety)
        self._held: OuterOutput | None = None
        self._last: OuterOutput | None = None
        self._unload_from: tuple[float, float] | None = None  # (time, reference) when unloading began
        self._unload_cap = math.inf
        self.unload_rate = 5000.0
        self.i_pos = 0.0  # scheduled: integral correction of the command, m
        self.i_track = 0.0  # scheduled: the tracking integral's correction of the command (a static hold), m
        self.static = False  # scheduled: the load programme does not move (core.params: hold_bandwidth_scale)
        self.static_time = 0.0  # scheduled: how long F_r has been unchanged, s
        self.hold_time = 0.0  # scheduled: how long the reference has been unchanged and the force in the band, s
        self._hold_reference: float | None = None
        self.cyclic = HarmonicCompensator(params.harmonics, params.harmonic_gain, params.harmonic_tracking_gain,
                                          params.harmonic_adaptive_floor)  # scheduled: sine programmes
        self._reference_seen: float | None = None  # F_r through the load cell's modelled bandwidth
        self._x_r_prev: float | None = None  # fixed/variable: x_r at the previous sample (None: not started)
        self._rebase = False  # fixed/variable: re-initialise e from the last command at the next step (reset)
        self.guard: ApproachGuard | None = None  # approach protection of the paper's laws (set_protection)
        self.overload_fraction = 0.02  # hold: the force may stay at most this fraction above F_r (set_protection)
        self._in_contact = False
        self._zero_hold: float | None = None  # pre-test zero (spectrum.start_time): the position held meanwhile

    def set_protection(self, safety: SafetyParams) -> None:
        """Approach protection (core.control.force.approach) for the fixed and variable laws while ``safety.enforce`` and
        ``safety.approach_protection`` are on; its progress is kept across changes of the limits."""
        self.overload_fraction = safety.contact_overshoot_pct / 100.0
        if not (safety.enforce and safety.approach_protection):
            self.guard = None
            return
        limits = ApproachLimits(safety.approach_speed, safety.approach_contact_speed, safety.approach_deceleration,
                                safety.approach_margin, safety.approach_loading_speed)
        if self.guard is None:
            self.guard = ApproachGuard(limits)
            if self._last is not None:
                self.guard.previous = self._last.position_command
                self.guard.done = self._last.in_contact
        else:
            self.guard.limits = limits

    def set_params(self, params: OuterParams) -> None:
        """New impedance / damping parameters, applied from the next step (state kept: no bump).
        A switch between the paper's laws and ``scheduled`` also switches an 'auto' estimator,
        which starts from the current estimates."""
        old = self.law
        self.params = params
        self.cyclic.set_params(params.harmonics, params.harmonic_gain, params.harmonic_tracking_gain,
                               params.harmonic_adaptive_floor)
        self.law = damping_law(params.damping_mode)
        est_params = self.estimator.params
        if est_params.method == "auto" and old.estimator != self.law.estimator:
            start = replace(est_params, initial_stiffness=self.estimator.stiffness,
                            initial_contact_position=self.estimator.contact_position)
            self.estimator = make_estimator(start, self.law.estimator)
            self.estimator.params = est_params
        if self.law.scheduled and not old.scheduled:
            self._command = None

    def set_estimator_params(self, params: EstimatorParams) -> None:
        """New estimator parameters (gains, bounds, contact detection) at a step boundary."""
        self.estimator.set_params(params)
        c = self.contact
        c.threshold, c.sigmas, c.persistence = params.contact_force_threshold, params.contact_sigmas, \
            params.contact_persistence

    def damping(self, force_error: float, force_error_rate: float) -> float:
        """B_d by the selected law."""
        return self.law.damping(self.params, force_error, force_error_rate, self._rate_threshold)

    def set_action(self, action: str, t: float, unload_rate: float) -> None:
        """Apply a safety action from the next step: hold / stop freeze the command where it is;
        unload ramps the force reference to zero at ``unload_rate``, then holds; none resumes."""
        if action == self.action:
            return
        self.action = action
        self.unload_rate = unload_rate
        held = self._last if action in (SafetyAction.HOLD, SafetyAction.STOP) else None
        self._held = None if held is None else replace(held, feedforward=(0.0, 0.0, 0.0))  # a hold does not move
        if action == SafetyAction.UNLOAD and self._last is not None:
            self._unload_from = (t, self._last.force_reference)
            self._unload_cap = self._last.position_command  # unloading never pushes further in
        if action == SafetyAction.NONE:
            self._unload_from = None
            self._rebase = True  # resume bumplessly from the command in force

    def _back_off_overload(self, dt: float, force: float) -> None:
        """``hold`` under force control: hold the position command, except while the measured force is more
        than ``contact_overshoot_pct`` (and 5 sigma_F) above the held reference; then back the command off (away from the
        specimen only) at the unload rate, ``unload_rate / K_m_hat``, so no hold leaves the specimen
        overloaded."""
        held = self._held
        if held is None:
            return
        bound = held.force_reference * (1.0 + self.overload_fraction) + 5.0 * self.tare.sigma  # 5 sigma_F: not on noise
        if force <= bound or held.force_reference < 0.0:
            return
        cmd = held.position_command - dt * self.unload_rate / max(held.stiffness, 1.0)
        self._held = OuterOutput(cmd, held.reference_position, held.force_reference, held.force_reference - force,
                                 0.0, held.damping, held.stiffness, held.contact_position, held.in_contact)
        self._last = self._held

    def reference(self, t: float) -> tuple[float, float, float, float]:
        """F_r and its derivatives at t, with an unload in progress overriding the spectrum."""
        if self._unload_from is not None:
            t0, f0 = self._unload_from
            f = max(0.0, f0 - self.unload_rate * (t - t0))
            return f, (-self.unload_rate if f > 0.0 else 0.0), 0.0, 0.0
        if self.law.reference_feedforward and self.params.reference_feedforward:
            return self.spectrum.derivatives(t)
        return self.spectrum.value(t), 0.0, 0.0, 0.0

    def step(self, dt: float, t: float, position: float, force: float) -> OuterOutput:
        """One outer-loop step at sample time t with the measured x_p and F_1."""
        if not (math.isfinite(position) and math.isfinite(force)):
            raise OuterInputError(f"non-finite outer-loop input: x_p={position!r}, F_1={force!r}")
        tare = self.tare
        raw = force
        force = raw - tare.offset
        sigma = tare.sigma
        # until the tare has TARE_MIN_SAMPLES readings its sigma_F says little (a few quantised readings can be
        # equal: sigma_F 0, and a contact level of 1 N on 1 N of noise), so no contact is judged yet and every
        # reading short of a gross one (TARE_GROSS times the contact level, noise taken as at least
        # contact_force_threshold: 20 N at the defaults) is free space for the tare
        judging = tare.frozen or tare.n >= TARE_MIN_SAMPLES
        in_contact = self.contact.step(force, sigma) if judging else False
        zeroing = t < self.spectrum.start_time  # a pre-test zero: hold still, the tare averages every reading
        if not tare.frozen:
            if in_contact:
                tare.freeze()
            elif (abs(force) < self.contact.on_level(sigma) if judging else
                  tare.n < 2 or abs(force) < TARE_GROSS * self.contact.on_level(max(sigma, self.contact.threshold))):
                tare.step(dt, raw, timed=not zeroing)  # a free-space reading: offset + noise
        self._in_contact = in_contact
        if self._held is not None:
            if self.action == SafetyAction.HOLD:
                self._back_off_overload(dt, force)
            held = self._held
            held.force, held.force_noise = force, sigma
            return held
        if zeroing:
            if self._zero_hold is None:
                self._zero_hold = position  # where the actuator is at the first sample
            x = self._zero_hold
            out = OuterOutput(x, x, 0.0, -force, 0.0, 0.0, self.estimator.stiffness, self.estimator.contact_position,
                              in_contact)
            out.force, out.force_noise = force, sigma
            self._last = out
            return out
        out = self._step_law(dt, t, position, force)
        if self._unload_from is not None and out.position_command > self._unload_cap:
            # the estimate may be wrong after a fault: an unload only ever moves away from the specimen
            out = OuterOutput(self._unload_cap, out.reference_position, out.force_reference, out.force_error,
                              out.force_error_rate, out.damping, out.stiffness, out.contact_position, out.in_contact)
        out.force, out.force_noise = force, sigma
        self._last = out
        if self._unload_from is not None and out.force_reference <= 0.0 and self.action == SafetyAction.UNLOAD:
            self._held = out  # unloaded: hold there
        return out

    def _step_law(self, dt: float, t: float, position: float, force: float) -> OuterOutput:
        p = self.params
        if self.law.scheduled:
            return self._step_scheduled(dt, t, position, force)
        f_r = self.reference(t)[0]
        est = self.estimator.step(dt, position, force, self._in_contact, self.tare.sigma)
        x_r = f_r / est.stiffness + est.contact_position
        started = self._initialise(x_r, position, est.in_contact)
        f_e = f_r - force
        if self._prev_error is None:
            self._prev_error = f_e
        raw_rate = (f_e - self._prev_error) / dt
        self._prev_error = f_e
        tau, self._rate_threshold = self.law.rate_filter(p, self.tare.sigma, dt)
        self.error_rate += (raw_rate - self.error_rate) * (dt / (tau + dt))
        b_d = self.damping(f_e, self.error_rate)
        if not started:  # the sample that (re)initialised e is given out as it is
            m = p.impedance_mass
            self.e_dot = (self.e_dot + dt * (f_e - p.impedance_stiffness * self.e) / m) / (1.0 + dt * b_d / m)
            self.e += dt * self.e_dot
        command = x_r + self.e
        guard = self.guard
        if guard is not None and self.law.approach_guard:
            prev = guard.previous
            limited = guard.limit(dt, command, est.contact_position, est.in_contact, force, f_r)
            if limited != command and prev is not None:
                # back-calculation: the impedance state follows the limited command, so the law takes over
                # from where the command is when the guard lets go
                self.e, self.e_dot = limited - x_r, (limited - prev) / dt
                command = limited
        return OuterOutput(
            command, x_r, f_r, f_e, self.error_rate, b_d, est.stiffness, est.contact_position, est.in_contact
        )

    def _initialise(self, x_r: float, position: float, in_contact: bool) -> bool:
        """Bumpless start of (28) (``initial_state: measured``): at the first sample e = x_p - x_r and
        e' = 0, so the raw command x_r + e starts at the piston; after a reset e restarts from the last
        command; out of contact a change of x_r (an estimate or reference jump) is absorbed by e, so the
        command never steps. ``reference`` keeps e(0) = 0: the command jumps to x_r at t = 0.
        True when e was (re)initialised at this sample."""
        started = False
        if self.params.initial_state == "measured":
            if self._x_r_prev is None:
                self.e, self.e_dot, started = position - x_r, 0.0, True
            elif self._rebase and self._last is not None:
                self.e, self.e_dot, started = self._last.position_command - x_r, 0.0, True
            elif not in_contact:
                self.e -= x_r - self._x_r_prev
        self._rebase = False
        self._x_r_prev = x_r
        return started

    def _step_scheduled(self, dt: float, t: float, position: float, force: float) -> OuterOutput:
        p = self.params
        f_r, f1, f2, f3 = self.reference(t)
        est = self.estimator.step(dt, position, force, self._in_contact, self.tare.sigma)
        k = est.stiffness
        x_r = f_r / k + est.contact_position
        f_e = f_r - force
        if self._prev_error is None:
            self._prev_error = f_e
        self.error_rate += ((f_e - self._prev_error) / dt - self.error_rate) * (dt / (p.error_rate_time_constant + dt))
        self._prev_error = f_e
        # noise-scheduled bandwidths: above noise_reference of measured load-cell noise the impedance bandwidth
        # falls as 1/sigma_F and the integral's as 1/sigma_F^2, so the noise they pass to the true force stays
        # bounded (the jitter of a loop of bandwidth w on white noise sigma grows as sigma sqrt(w)); the integral is
        # never faster than the impedance it corrects, so with a quiet load cell a fast setting cannot ring through
        # the command filter, and the same setting at a noisy one runs at most with the impedance
        scale = min(1.0, p.noise_reference / self.tare.sigma) if self.tare.sigma > 0.0 else 1.0
        w, w_int = p.scheduled_bandwidths(scale)
        # a static programme (judged on the samples before this one): the load-cell loops slow down by
        # hold_bandwidth_scale, so they average the load cell's noise over longer, while the model (the RLS and the
        # feed-forward) carries a step; a moving programme (a sine) keeps the noise-scheduled bandwidths
        if self.static:
            w, w_int = w * p.hold_bandwidth_scale, w_int * p.hold_bandwidth_scale
        held = self.hold_time >= p.hold_time  # a static hold: still, in contact, the force in the band
        zeta = p.scheduled_damping_ratio
        m_d, b_d = k / (w * w), 2.0 * zeta * k / w
        if self._command is None:
            self._command = position
        band = max(p.integral_band, 4.0 * self.tare.sigma)
        integrating = est.in_contact and abs(f_e) < band
        if integrating:
            # slow integral of F_E (conditional: only once the force is near its reference) removes
            # what the model error term cannot see: the position loop's own steady error
            self.i_pos += dt * w_int * f_e / k
        # cyclic compensation (a sine programme): the force the periodic error needs, learnt at its harmonics
        # (only with the programme known: a reference streamed live has no phase to lock to)
        cyc = self.spectrum.cyclic(t) if self._unload_from is None and p.reference_feedforward else None
        seen = f_r if self._reference_seen is None or not math.isfinite(p.force_sensor_bandwidth) else \
            self._reference_seen + (1.0 - math.exp(-2.0 * math.pi * p.force_sensor_bandwidth * dt)) * (
                f_r - self._reference_seen)
        self._reference_seen = seen  # the reading a perfect F_r would give: the same lag as F_1's
        c0, c1, c2, c3 = self.cyclic.step(dt, cyc, seen - force, integrating, w_int if integrating else 0.0,
                                          self.tare.sigma)
        x_c = self.i_pos + c0 / k  # the corrections on top of the model's x_r and the impedance's e
        # static: F_r unchanged and, for a known programme, its derivatives zero (a step is static from the sample
        # after it); a reference streamed live, which has no derivatives, only once unchanged for hold_time
        unchanged = self._unload_from is None and f1 == 0.0 and f2 == 0.0 and f_r == self._hold_reference
        self.static_time = self.static_time + dt if unchanged else 0.0
        # a static hold: that, in contact, with the force within the integral's band for hold_time; once in it, only
        # a force twice as far out ends it (a noise sample beyond the band does not)
        still = unchanged and est.in_contact and abs(f_e) < (2.0 * band if held else band)
        self.hold_time = self.hold_time + dt if still else 0.0
        known = self.law.reference_feedforward and p.reference_feedforward
        self.static = unchanged and (known or self.static_time >= p.hold_time)
        self._hold_reference = f_r
        if held and still and p.tracking_integral_bandwidth > 0.0:
            # tracking integral: i' = w_x (x_t - x_p), x_t the target without it, so i follows the position loop's
            # own slow deficit (the flow disturbance) on the LVDT, at a first-order pace w_x; only in a hold, where
            # the target is still (a moving target's lag, or the piston catching up at the end of a rise, is not
            # a deficit: integrated, it overshoots)
            self.i_track += dt * p.tracking_integral_bandwidth * (x_r + self.e + x_c - position)
        x_c += self.i_track
        target = x_r + self.e + x_c
        if not est.in_contact and f_r > self.contact.on_level(self.tare.sigma):
            # no contact yet where the estimate put it: keep approaching (beyond the braking distance)
            target = max(target, self._command + p.approach_speed**2 / (2.0 * p.approach_deceleration)
                         + p.approach_speed * dt)
        f1 += c1
        f2 += c2
        f3 += c3
        smooth = f1 / k + self.e_dot  # velocity of the target's smooth part (fed forward)
        pred = self._command + smooth * dt
        delta = target - pred
        # approach-speed shaping: trapezoidal profile, at most approach_speed, braking at approach_deceleration
        top = p.approach_speed if not est.in_contact else min(p.approach_speed, p.loading_speed)
        v_lim = min(top - min(abs(smooth), top),
                    math.sqrt(2.0 * p.approach_deceleration * abs(delta)))
        limited = abs(delta) > v_lim * dt
        e_ddot = 0.0
        if est.in_contact:
            # m_d e'' + B_d e' + K_m_hat e = F_E - K_m_hat (x_r - x_p) = F1_hat(x_p) - F_1: e answers the
            # force error the model does not explain, not the position loop still catching up (no windup)
            f_model = k * (position - est.contact_position) - force - k * self.e
            self.e_dot = (self.e_dot + dt * f_model / m_d) / (1.0 + dt * b_d / m_d)
            self.e += dt * self.e_dot
            e_ddot = (f_model - b_d * self.e_dot) / m_d
            target = x_r + self.e + x_c
            smooth = f1 / k + self.e_dot
            pred = self._command + smooth * dt
            delta = target - pred
        if limited:
            # the profile itself is not fed forward: the command filter rounds its corners, so the
            # stop stays monotone (feeding its velocity forward was measured to triple the overshoot)
            self._command = pred + (v_lim * dt if delta > 0 else -v_lim * dt)
            ff = (smooth, 0.0, 0.0)
        else:
            self._command = target
            ff = (smooth, f2 / k + e_ddot, f3 / k)
        return OuterOutput(
            self._command, x_r, f_r, f_e, self.error_rate, b_d, k, est.contact_position, est.in_contact, ff
        )
