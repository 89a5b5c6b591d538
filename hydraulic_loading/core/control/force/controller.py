"""The force loop's shell: everything around the force law (core.control.force.law).

Per sample, in this order: the load-cell tare and the contact detector; a safety hold (the command frozen, backed
off an overload) or the pre-test zero (the actuator held where it is) answer without the law; otherwise the
load programme's F_r (or an unload's ramp), the environment estimate (eq. 34 or RLS), the test phase
(core.control.force.phases), the law, the approach protection of the paper's laws, and an unload's cap (it only
ever moves away from the specimen). The law is chosen by ``outer.damping_mode``: fixed and variable are the paper's
(core.control.force.paper), scheduled is ours (core.control.force.scheduled).
"""

from __future__ import annotations

import math
from dataclasses import replace

from ...params import EstimatorParams, OuterParams, SafetyAction, SafetyParams
from ..spectra import LoadSpectrum
from .approach import ApproachGuard, ApproachLimits
from .contact import ContactDetector
from .estimator import make_estimator
from .law import ForceLaw, ImpedanceState, LawInput, OuterOutput
from .paper import PaperImpedance
from .phases import Phase, PhaseMachine
from .scheduled import ScheduledImpedance, settle_band
from .tare import LoadCellTare

__all__ = ["FORCE_LAWS", "ImpedanceController", "OuterInputError", "OuterOutput", "make_force_law"]

# readings the tare takes before its sigma_F alone sets the contact level: sigma_F then has a relative error of
# about 1 / sqrt(2 (n - 1)) = 14 %, so the level, 5 sigma_F, is at least 3.5 true sigma with 95 % confidence
TARE_MIN_SAMPLES = 25
TARE_GROSS = 4.0  # meanwhile a reading beyond this many contact levels is no free-space reading (an overload)

FORCE_LAWS: dict[str, type[PaperImpedance] | type[ScheduledImpedance]] = {
    "fixed": PaperImpedance, "variable": PaperImpedance, "scheduled": ScheduledImpedance}


def make_force_law(params: OuterParams) -> ForceLaw:
    """The law ``params.damping_mode`` names."""
    return FORCE_LAWS[params.damping_mode](params)


class OuterInputError(ValueError):
    """The outer loop was given a non-finite input."""


class ImpedanceController:
    """``step(dt, t, position, force)`` -> OuterOutput; owns the law, the estimator, tare, contact and phases."""

    def __init__(self, params: OuterParams, estimator: EstimatorParams, spectrum: LoadSpectrum) -> None:
        self.params = params
        self.law = make_force_law(params)
        self.impedance = ImpedanceState()
        self.phases = PhaseMachine(params.hold.time)
        self.estimator = make_estimator(estimator, self.law.estimator)
        self.tare = LoadCellTare(params.tare.time, params.tare.noise_floor)
        self.contact = ContactDetector(estimator.contact_force_threshold, estimator.contact_sigmas,
                                       estimator.contact_persistence)
        self.spectrum = spectrum
        self.action: str = SafetyAction.NONE  # the safety action in force (core.control.safety)
        self._held: OuterOutput | None = None
        self._last: OuterOutput | None = None
        self._unload_from: tuple[float, float] | None = None  # (time, reference) when unloading began
        self._unload_cap = math.inf
        self.unload_rate = 5000.0
        self.guard: ApproachGuard | None = None  # approach protection of the paper's laws (set_protection)
        self.overload_fraction = 0.02  # hold: the force may stay at most this fraction above F_r (set_protection)
        self._in_contact = False
        self._zero_hold: float | None = None  # pre-test zero (spectrum.start_time): the position held meanwhile

    @property
    def phase(self) -> Phase:
        return self.phases.state.phase

    def set_protection(self, safety: SafetyParams) -> None:
        """Approach protection (core.control.force.approach) for the paper's laws while ``safety.enforce`` and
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
        """New parameters from the next step (state kept: no bump). A switch of law family starts the new law
        from the piston; it also switches an 'auto' estimator, which starts from the current estimates."""
        old = self.law
        self.params = params
        self.phases.hold_time = params.hold.time
        if FORCE_LAWS[params.damping_mode] is type(old):
            old.set_params(params)
            return
        self.law = make_force_law(params)
        est_params = self.estimator.params
        if est_params.method == "auto" and old.estimator != self.law.estimator:
            start = replace(est_params, initial_stiffness=self.estimator.stiffness,
                            initial_contact_position=self.estimator.contact_position)
            self.estimator = make_estimator(start, self.law.estimator)
            self.estimator.params = est_params

    def set_estimator_params(self, params: EstimatorParams) -> None:
        """New estimator parameters (gains, bounds, contact detection) at a step boundary."""
        self.estimator.set_params(params)
        c = self.contact
        c.threshold, c.sigmas, c.persistence = params.contact_force_threshold, params.contact_sigmas, \
            params.contact_persistence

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
            self.law.resume()  # resume bumplessly from the command in force

    def hold_at(self, position: float) -> None:
        """Under a hold, hold the piston where it is (``position``, the measured x_p) instead of the command: after a
        specimen failure the command has run ahead into the space the specimen left."""
        if self._held is not None and self.action == SafetyAction.HOLD:
            self._held = replace(self._held, position_command=position, reference_position=position)
            self._last = self._held

    def _back_off_overload(self, dt: float, force: float) -> None:
        """``hold`` under force control: hold the position command, except while the measured force is more than
        ``contact_overshoot_pct`` (and 5 sigma_F) above the held reference; then back the command off (away from
        the specimen only) at the unload rate, ``unload_rate / K_m_hat``, so no hold leaves the specimen
        overloaded."""
        held = self._held
        if held is None:
            return
        bound = held.force_reference * (1.0 + self.overload_fraction) + 5.0 * self.tare.sigma  # 5 sigma_F: not noise
        if force <= bound or held.force_reference < 0.0:
            return
        cmd = held.position_command - dt * self.unload_rate / max(held.stiffness, 1.0)
        self._held = OuterOutput(cmd, held.reference_position, held.force_reference, held.force_reference - force,
                                 0.0, held.damping, held.stiffness, held.contact_position, held.in_contact)
        self._last = self._held

    def reference(self, t: float) -> tuple[float, float, float, float]:
        """F_r and its derivatives at t (zeros where the law is not given them), an unload overriding the
        programme."""
        if self._unload_from is not None:
            t0, f0 = self._unload_from
            f = max(0.0, f0 - self.unload_rate * (t - t0))
            return f, (-self.unload_rate if f > 0.0 else 0.0), 0.0, 0.0
        if self._known:
            return self.spectrum.derivatives(t)
        return self.spectrum.value(t), 0.0, 0.0, 0.0

    @property
    def _known(self) -> bool:
        """The law is given the programme's derivatives (the programme is known, not streamed live)."""
        return self.law.reference_feedforward and self.params.reference_feedforward

    def step(self, dt: float, t: float, position: float, force: float) -> OuterOutput:
        """One outer-loop step at sample time t with the measured x_p and F_1."""
        if not (math.isfinite(position) and math.isfinite(force)):
            raise OuterInputError(f"non-finite outer-loop input: x_p={position!r}, F_1={force!r}")
        force, sigma = self._tare(dt, t, force)
        if self._held is not None:
            self.phases.enter(Phase.HELD)
            if self.action == SafetyAction.HOLD:
                self._back_off_overload(dt, force)
            held = self._held
            held.force, held.force_noise = force, sigma
            return held
        if t < self.spectrum.start_time:  # the pre-test zero
            self.phases.enter(Phase.ZERO)
            if self._zero_hold is None:
                self._zero_hold = position  # where the actuator is at the first sample
            x = self._zero_hold
            out = OuterOutput(x, x, 0.0, -force, 0.0, 0.0, self.estimator.stiffness, self.estimator.contact_position,
                              self._in_contact)
            out.force, out.force_noise = force, sigma
            self._last = out
            return out
        out = self._step_law(dt, t, position, force)
        out.force, out.force_noise = force, sigma
        self._last = out
        if self._unload_from is not None and out.force_reference <= 0.0 and self.action == SafetyAction.UNLOAD:
            self._held = out  # unloaded: hold there
        return out

    def _tare(self, dt: float, t: float, raw: float) -> tuple[float, float]:
        """(tared F_1, sigma_F before this reading), with the tare and the contact detector advanced: until the
        tare has TARE_MIN_SAMPLES readings no contact is judged, and every reading short of a gross one (TARE_GROSS
        contact levels, noise taken as at least contact_force_threshold) is free space for it."""
        tare = self.tare
        force = raw - tare.offset
        sigma = tare.sigma
        judging = tare.frozen or tare.n >= TARE_MIN_SAMPLES
        in_contact = self.contact.step(force, sigma) if judging else False
        if not tare.frozen:
            if in_contact:
                tare.freeze()
            elif (abs(force) < self.contact.on_level(sigma) if judging else
                  tare.n < 2 or abs(force) < TARE_GROSS * self.contact.on_level(max(sigma, self.contact.threshold))):
                tare.step(dt, raw, timed=t >= self.spectrum.start_time)  # a free-space reading: offset + noise
        self._in_contact = in_contact
        return force, sigma

    def _step_law(self, dt: float, t: float, position: float, force: float) -> OuterOutput:
        sigma = self.tare.sigma
        reference = self.reference(t)
        est = self.estimator.step(dt, position, force, self._in_contact, sigma)
        unloading = self._unload_from is not None
        phase = self.phases.judge(dt, reference, est.in_contact, reference[0] - force, settle_band(self.params, sigma),
                                  unloading, self._known)
        last = None if self._last is None else self._last.position_command
        x = LawInput(dt, t, position, force, sigma, reference, est, self.contact.on_level(sigma), unloading, last,
                     phase, self.spectrum)
        out = self.law.step(x, self.impedance)
        guard = self.guard
        if guard is not None and self.law.approach_guard:
            prev = guard.previous
            limited = guard.limit(dt, out.position_command, est.contact_position, est.in_contact, force,
                                  out.force_reference)
            if limited != out.position_command and prev is not None:
                self.law.back_calculate(dt, limited, prev, out.reference_position, self.impedance)
                out.position_command = limited
        if unloading and out.position_command > self._unload_cap:
            # the estimate may be wrong after a fault: an unload only ever moves away from the specimen
            out = OuterOutput(self._unload_cap, out.reference_position, out.force_reference, out.force_error,
                              out.force_error_rate, out.damping, out.stiffness, out.contact_position, out.in_contact)
        return out
