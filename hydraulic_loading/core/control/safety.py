"""Specimen protection: a limit table with graded, latching actions, signal validity and specimen health.

Like a commercial test controller's limit detectors: each watched signal has a lower and an upper
bound and an action, in rising severity ``indicate`` < ``hold`` (hold the current position
command) < ``unload`` (ramp the force reference to zero at ``unload_rate``, then hold) < ``stop``
(valve to null, controllers frozen, the run ends). A trip latches until ``reset()``; the most
severe latched action is in force. Invalid samples (NaN, inf, outside the physical range) trip
``validity_action``. Specimen health: once the stiffness estimate has settled after first contact
its value is the reference; a drop beyond ``stiffness_drop_pct`` or a sudden loss of load
(fracture) trips ``health_action`` and reports the cycle count at that moment.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from ..params import SEVERITY, SafetyAction, SafetyParams

DIVERGED_VELOCITY = 100.0  # m/s: no estimate of this rig's piston velocity is ever near it (valve top speed 1.15)
# a force limit is a one-sided test on the load cell: it trips above bound + 5 sigma_F, so a true force at the
# bound trips with probability Q(5) = 2.9e-7 per sample (no false alarm in 10^6 samples)
NOISE_SIGMAS = 5.0





# the physical range a sample of each signal can have on this rig; outside it the sample is invalid
PHYSICAL_RANGE = {
    "position": (-1.0, 1.0),
    "force": (-1e6, 1e6),
    "pressure_a": (-1e6, 1e8),
    "pressure_b": (-1e6, 1e8),
}


class _Frozen:
    """How long one sensor's reading has stayed identical, and how far the piston moved meanwhile."""

    __slots__ = ("at", "count", "last")

    def __init__(self) -> None:
        self.last, self.count, self.at = math.nan, 0, 0.0

    def update(self, value: float, position: float, samples: int) -> float:
        """The piston's travel while ``value`` has been frozen for at least ``samples`` samples, else 0."""
        if value == self.last and value != 0.0:
            self.count += 1
            if self.count == 1:
                self.at = position
            return abs(position - self.at) if self.count >= samples else 0.0
        self.last, self.count = value, 0
        return 0.0


@dataclass(frozen=True)
class Trip:
    """One limit trip: what, when, how far, which action, and the cycle count then."""

    time: float
    source: str
    value: float
    bound: float
    action: str
    cycles: float
    message: str


@dataclass(slots=True)
class SafetySignals:
    """What the supervisor watches at one sample."""

    time: float
    force: float
    force_reference: float
    position: float
    velocity: float
    pressure_a: float
    pressure_b: float
    valve_saturated: bool
    stiffness_estimate: float
    in_contact: bool
    cycles: float = 0.0
    force_noise: float = 0.0  # sigma_F measured by the tare, N: force limits are tested 5 sigma_F beyond the bound
    valve_voltage: float = 0.0  # u of the previous sample, V (the chatter detector)


@dataclass
class SafetySupervisor:
    """``step(dt, signals)`` -> the action in force; trips latch until ``reset()``."""

    params: SafetyParams = field(default_factory=SafetyParams)
    trips: list[Trip] = field(default_factory=list)
    action: str = SafetyAction.NONE
    invalid_samples: int = 0
    cycle_counter: Any = None  # t -> completed load cycles (the spectrum's), reported with each trip

    def __post_init__(self) -> None:
        self._sat_time = 0.0
        self._reached = False
        self._first_contact: float | None = None
        self._k_ref: float | None = None
        self._force_avg: float | None = None
        self._ref_avg = 0.0
        self._tripped: set[str] = set()
        self._ref_last: float | None = None
        self._last_force: float | None = None
        self._frozen = {name: _Frozen() for name in ("force", "pressure_a", "pressure_b", "position")}
        self._noise = 0.0  # sigma_F of the last step: a stuck position sensor is one frozen while the load moves
        self._drop_time = 0.0
        self._ref_jump = -math.inf
        self._u_last: float | None = None
        self._du2 = 0.0  # running mean of (u_k - u_k-1)^2 over chatter_window

    def reset(self) -> None:
        """Clear the latched action (the trips stay in the history)."""
        self.action = SafetyAction.NONE
        self._tripped.clear()
        self._sat_time = 0.0

    def trip(self, t: float, source: str, value: float, bound: float, action: str, cycles: float, why: str) -> None:
        if source in self._tripped:
            return
        self._tripped.add(source)
        if not self.params.enforce:
            action = SafetyAction.INDICATE
        self.trips.append(Trip(t, source, value, bound, action, cycles, why))
        if SEVERITY[action] > SEVERITY[self.action]:
            self.action = action

    def sample_ok(self, t: float, position: float, force: float, pressure_a: float, pressure_b: float,
                  dt: float = 0.0) -> bool:
        """``validate`` for the rig's four sensors (the hot path: no allocation when valid), plus a
        plausibility check: the load cell cannot jump more than ``max_force_rate`` x dt between samples
        (a spike); such a sample is rejected and counted, and trips ``implausible_action``."""
        if (-1.0 <= position <= 1.0 and -1e6 <= force <= 1e6 and -1e6 <= pressure_a <= 1e8
                and -1e6 <= pressure_b <= 1e8):
            last = self._last_force
            self._last_force = force  # compared with the previous raw sample: a spike is 2 jumps, a step 1
            # a reading frozen while the piston moves: a stuck sensor
            p, fr = self.params, self._frozen
            for name, value, unit in (("force", force, "N"), ("pressure_a", pressure_a, "Pa"),
                                      ("pressure_b", pressure_b, "Pa")):
                moved = fr[name].update(value, position, p.stuck_samples)
                if moved > p.stuck_motion:
                    self.invalid_samples += 1
                    self.trip(t, f"stuck {name}", value, float(fr[name].count), p.validity_action, self.cycles_at(t),
                              f"{name} frozen at {value:.6g} {unit} for {fr[name].count} samples while the piston "
                              f"moved {moved * 1e3:.3f} mm")
                    return False
            # the LVDT frozen while the load moved 12 sigma_F (1 N at least): the piston moved, its sensor did not
            moved = fr["position"].update(position, force, p.stuck_samples)
            if moved > max(12.0 * self._noise, 1.0):
                self.invalid_samples += 1
                self.trip(t, "stuck position", position, float(fr["position"].count), p.validity_action,
                          self.cycles_at(t), f"position frozen at {position * 1e3:.4f} mm for "
                          f"{fr['position'].count} samples while the load moved {moved:.1f} N")
                return False
            if dt > 0.0 and last is not None and abs(force - last) > self.params.max_force_rate * dt:
                self.invalid_samples += 1
                self.trip(t, "implausible force", force - last, self.params.max_force_rate * dt,
                          self.params.implausible_action, self.cycles_at(t),
                          f"load cell jumped {force - last:+.1f} N in one sample")
                return False
            return True  # NaN fails every comparison, so it lands below
        return self.validate(t, {"position": position, "force": force, "pressure_a": pressure_a,
                                 "pressure_b": pressure_b}, self.cycles_at(t))

    def cycles_at(self, t: float) -> float:
        return self.cycle_counter(t) if self.cycle_counter is not None else 0.0

    def validate(self, t: float, samples: dict[str, float], cycles: float = 0.0) -> bool:
        """True if every sample is finite and physical; else count it and trip the validity action."""
        ok = True
        for name, value in samples.items():
            lo, hi = PHYSICAL_RANGE.get(name, (-math.inf, math.inf))
            if not (math.isfinite(value) and lo <= value <= hi):
                ok = False
                self.invalid_samples += 1
                self.trip(t, f"invalid {name}", value, math.nan, self.params.validity_action, cycles,
                          f"{name} sample {value!r} is not a valid reading")
        return ok

    def stale(self, t: float, what: str, periods: int, cycles: float = 0.0) -> None:
        """An input has been missing for ``periods`` periods."""
        if periods >= self.params.stale_periods:
            self.trip(t, f"stale {what}", float(periods), float(self.params.stale_periods),
                      self.params.watchdog_action, cycles, f"no valid {what} for {periods} periods")

    def step(self, dt: float, s: SafetySignals) -> str:
        p, t = self.params, s.time
        self._noise = s.force_noise
        if not (abs(s.velocity) <= DIVERGED_VELOCITY and math.isfinite(s.stiffness_estimate)):
            # an estimate ran away (an unstable setting, a numerical failure): whatever else trips, stop
            self.trip(t, "estimate diverged", s.velocity, DIVERGED_VELOCITY, SafetyAction.STOP, self.cycles_at(t),
                      f"state estimate diverged (velocity {s.velocity:.3g} m/s, K_m_hat {s.stiffness_estimate:.3g} N/m)")
        if s.in_contact and self._first_contact is None:
            self._first_contact = t
        c: float | None = s.cycles
        if not (p.contact_force_low <= s.force <= p.contact_force_high):
            self._range(t, "contact force", s.force, p.contact_force_low, p.contact_force_high, p.contact_force_action,
                        self.cycles_at(t))
        if not (p.position_low <= s.position <= p.position_high):
            self._range(t, "position", s.position, p.position_low, p.position_high, p.position_action, self.cycles_at(t))
        if abs(s.velocity) > p.velocity_limit:
            self._range(t, "velocity", abs(s.velocity), -math.inf, p.velocity_limit, p.velocity_action, self.cycles_at(t))
        if not (p.pressure_low <= s.pressure_a <= p.pressure_high and p.pressure_low <= s.pressure_b <= p.pressure_high):
            for name, value in (("pressure A", s.pressure_a), ("pressure B", s.pressure_b)):
                self._range(t, name, value, p.pressure_low, p.pressure_high, p.pressure_action, self.cycles_at(t))
        if self.cycle_counter is not None:
            c = None  # computed on demand below
        u = s.valve_voltage
        if self._u_last is not None:
            self._du2 += min(1.0, dt / p.chatter_window) * ((u - self._u_last) ** 2 - self._du2)
            if self._du2 > p.chatter_limit * p.chatter_limit:
                self.trip(t, "valve chatter", math.sqrt(self._du2), p.chatter_limit, p.chatter_action, self._c(t, c),
                          f"the valve command changes by {math.sqrt(self._du2):.2f} V RMS a sample: the position loop "
                          "limit-cycles")
        self._u_last = u
        self._sat_time = self._sat_time + dt if s.valve_saturated else 0.0
        if self._sat_time > p.saturation_time_limit:
            self.trip(t, "valve saturation", self._sat_time, p.saturation_time_limit, p.saturation_action, self._c(t, c),
                      f"valve saturated for {self._sat_time:.3f} s")
        ref = s.force_reference
        if self._ref_last is not None and abs(ref - self._ref_last) > 0.02 * max(abs(ref), 1.0):
            self._ref_jump = t  # a step of the reference: the error needs time to settle
        self._ref_last = ref
        if ref > 0 and s.force >= ref:
            self._reached = True
        if self._reached and t - self._ref_jump >= p.force_error_delay:
            err = abs(ref - s.force)
            if err > p.force_error_limit and self.action not in (SafetyAction.UNLOAD, SafetyAction.STOP):
                self.trip(t, "force error", err, p.force_error_limit, p.force_error_action, self._c(t, c),
                          f"|F_r - F_1| = {err:.1f} N")
        if (self._first_contact is not None and t - self._first_contact <= 0.5 and ref > 0
                and s.force - ref > p.contact_overshoot_pct / 100.0 * ref + NOISE_SIGMAS * s.force_noise):
            self.trip(t, "approach overshoot", s.force - ref, p.contact_overshoot_pct / 100.0 * ref,
                      p.contact_overshoot_action, self._c(t, c), f"contact force {s.force - ref:.2f} N above the reference")
        self._health(dt, s, c)
        return self.action

    def _c(self, t: float, c: float | None) -> float:
        return self.cycles_at(t) if c is None else c

    def _range(self, t: float, name: str, value: float, lo: float, hi: float, action: str, cycles: float) -> None:
        if value > hi:
            self.trip(t, f"{name} high", value, hi, action, cycles, f"{name} {value:.6g} above {hi:.6g}")
        elif value < lo:
            self.trip(t, f"{name} low", value, lo, action, cycles, f"{name} {value:.6g} below {lo:.6g}")

    def _health(self, dt: float, s: SafetySignals, c: float | None) -> None:
        p = self.params
        if self._first_contact is None:
            return
        if self._k_ref is None and s.time - self._first_contact >= p.health_settle_time:
            self._k_ref = s.stiffness_estimate
        if self._k_ref is not None:
            drop = (1.0 - s.stiffness_estimate / self._k_ref) * 100.0
            self._drop_time = self._drop_time + dt if drop > p.stiffness_drop_pct else 0.0
            if self._drop_time >= p.health_confirm_time:
                cyc = self._c(s.time, c)
                self.trip(s.time, "stiffness drop", drop, p.stiffness_drop_pct, p.health_action, cyc,
                          f"specimen stiffness down {drop:.1f} % from {self._k_ref:.0f} N/m at cycle {cyc:g}")
            # fracture: the load falls far below its recent level while the reference did not
            if self._force_avg is not None and self._force_avg > 1.0 and s.force_reference > 0:
                lost = (1.0 - s.force / self._force_avg) * 100.0
                ref_drop = (1.0 - s.force_reference / self._ref_avg) * 100.0 if self._ref_avg > 1.0 else 0.0
                if lost > p.fracture_drop_pct and ref_drop < 0.5 * p.fracture_drop_pct:
                    cyc = self._c(s.time, c)
                    self.trip(s.time, "fracture", lost, p.fracture_drop_pct, p.health_action, cyc,
                              f"load fell {lost:.0f} % within ~10 ms at cycle {cyc:g}")
        a = min(1.0, dt / 0.01)  # 10 ms averages of the load and its reference
        if self._force_avg is None:
            self._force_avg, self._ref_avg = s.force, s.force_reference
        else:
            self._force_avg += a * (s.force - self._force_avg)
            self._ref_avg += a * (s.force_reference - self._ref_avg)
