"""Bench physics: valve-controlled double-acting cylinder pushing a specimen through an SEA spring.

States (x_p, v, P_L): piston position, velocity and load pressure. Equations, with ERRATA 1-4:

    m_p v'          = A_p P_L - B_p v - F_1                       (2) with the contact force (E1)
    V_t/(4 beta_e) P_L' = -A_p v - C_t P_L + q(t) + Q_L            (3)
    Q_L             = k_t u sqrt(P_s - sign(u) P_L)                (5), (6)
    F_1             = K_m (x_p - x_e) if x_p > x_e else 0          (27), K_m from (1)
    q(t)            = -Delta_1(t) m_p V_t / (4 A_p beta_e)         so that (40) enters (7) as written (E3)

The valve input u is held over each control period; with a spool model (core.bench.plant, ``valve.*``) the flow
law acts on the spool position s, which lags u by a second-order filter integrated with the hydraulics.
The plant is integrated with fixed-step RK4, sub-steps no longer than ``max_substep``. The environment
(K_m, x_e) is sampled once per control period, at its start. The valve's square-root argument is
floored at zero (no reverse flow through a valve edge when |P_L| > P_s, which Assumption (8) excludes in normal work).

The servo valve's spool:

The paper's valve is static: the flow follows the voltage within the control period. A real servo
valve's spool lags its command. Here, in voltage units (s = spool position scaled so that s = u in
steady state):

    s'' = omega_v^2 (u + u_0 - s) - 2 zeta_v omega_v s',    |s| <= u_max (the spool's stroke)
    Q_L = k_t s sqrt(P_s - sign(s) P_L)                                    eq. (5) on the spool

omega_v = 2 pi ``natural_frequency`` (inf: the static valve, s = u, the paper's and the default),
zeta_v = ``damping_ratio``, u_0 = ``null_bias`` (a spool off centre at zero command). A flapper-nozzle
valve of this size has a -90 deg frequency of 100-200 Hz, a direct-drive valve a few hundred hertz.
Hysteresis is not modelled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..params import PlantParams, SensorParams, ValveParams, series_stiffness
from .sensors import SensorBank


class PlantInputError(ValueError):
    """The plant was given a non-finite or out-of-range input."""


@dataclass(slots=True)
class SensorSample:
    """What the rig's sensors measure at one instant."""

    time: float
    position: float  # x_p, LVDT, m
    force: float  # F_1, load cell, N
    pressure_a: float  # P_A, cap-side chamber, Pa
    pressure_b: float  # P_B, rod-side chamber, Pa

    @property
    def load_pressure(self) -> float:
        """P_L = P_A - P_B."""
        return self.pressure_a - self.pressure_b


@dataclass(slots=True)
class GroundTruth:
    """The plant's true state, for analysis only (a controller never sees it)."""

    time: float
    position: float
    velocity: float
    acceleration: float
    load_pressure: float
    force: float
    stiffness: float  # K_m, N/m
    contact_position: float  # x_e, m


class BenchPlant:
    """The simulated rig. ``step(dt, u)`` integrates one control period with u held."""

    def __init__(self, params: PlantParams, sensors: SensorParams | None = None,
                 valve: ValveParams | None = None) -> None:
        self.params = params
        self.valve = valve or ValveParams()
        self.time = 0.0
        self.position = params.initial_position
        self.velocity = 0.0
        self.load_pressure = 0.0
        self.spool = self.valve.null_bias  # s, V (at rest at its null)
        self.spool_rate = 0.0  # s', V/s
        self.sensors = SensorBank(sensors or SensorParams(), params.seed)
        self._measured_at: float | None = None
        self._configure()

    def _configure(self) -> None:
        p = self.params
        self._inv_m = 1.0 / p.piston_mass
        self._c_p = 4.0 * p.bulk_modulus / p.total_volume
        self._q_scale = -p.piston_mass * p.total_volume / (4.0 * p.piston_area * p.bulk_modulus)
        self._omega_d = 2.0 * math.pi * p.disturbance_frequency
        self._q_amp = self._q_scale * p.disturbance_amplitude
        self._deriv = self._make_derivative()
        self._env_time = math.nan
        self._env = (0.0, 0.0)

    def _make_derivative(self):
        """A closure over plain floats: (x, v, P_L, u, q, K_m, x_e) -> (v', P_L'); x' = v."""
        p = self.params
        area, damping, inv_m = p.piston_area, p.viscous_damping, self._inv_m
        supply, gain, leak, c_p = p.supply_pressure, p.valve_flow_gain, p.leakage_coefficient, self._c_p
        sqrt = math.sqrt

        def deriv(x: float, v: float, p_l: float, u: float, q: float, k_m: float, x_e: float) -> tuple:
            f1 = k_m * (x - x_e) if x > x_e else 0.0
            arg = supply - p_l if u >= 0.0 else supply + p_l
            q_l = gain * u * sqrt(arg) if arg > 0.0 else 0.0
            return (area * p_l - damping * v - f1) * inv_m, c_p * (q_l + q - area * v - leak * p_l)

        return deriv

    def disturbance_flow(self, t: float) -> float:
        """q(t) that makes Delta_1 of eq. (40) appear in model (7) (E3)."""
        return self._q_amp * math.sin(self._omega_d * t)

    def set_params(self, params: PlantParams) -> None:
        """Apply new physical parameters at a step boundary (state is kept)."""
        self.params = params
        self._configure()

    def set_valve(self, valve: ValveParams) -> None:
        """A new spool model at a step boundary; the spool keeps its position (s = u at once when static)."""
        self.valve = valve

    # -- environment -------------------------------------------------------------------------
    def specimen_stiffness(self, t: float) -> float:
        """K_1(t): initial value, optional sudden step, optional linear degradation."""
        p = self.params
        k = p.stiffness_step_value if t >= p.stiffness_step_time else p.specimen_stiffness
        if t > p.stiffness_degradation_start:
            k = max(0.01 * k, k - p.stiffness_degradation_rate * (t - p.stiffness_degradation_start))
        return k

    def environment(self, t: float) -> tuple[float, float]:
        """(K_m, x_e) at time t, K_m from eq. (1) (cached for the last time asked)."""
        if t != self._env_time:
            self._env = series_stiffness(self.params.sea_stiffness, self.specimen_stiffness(t)), self.params.contact_position
            self._env_time = t
        return self._env

    def contact_force(self, x: float, t: float) -> float:
        """F_1 by eq. (27)."""
        k_m, x_e = self.environment(t)
        return k_m * (x - x_e) if x > x_e else 0.0

    # -- dynamics ----------------------------------------------------------------------------
    def derivatives(self, t: float, x: float, v: float, p_l: float, u: float) -> tuple[float, float, float]:
        """(x_p', v', P_L') at state (x, v, P_L) and valve input u (environment sampled at t)."""
        k_m, x_e = self.environment(t)
        dv, dp_l = self._deriv(x, v, p_l, u, self.disturbance_flow(t), k_m, x_e)
        return v, dv, dp_l

    def step(self, dt: float, u: float) -> None:
        """Integrate [t, t + dt] with valve input u held (RK4, sub-steps <= max_substep)."""
        if not (dt > 0.0 and math.isfinite(dt)):
            raise PlantInputError(f"time step must be positive and finite, got {dt!r}")
        if not math.isfinite(u):
            raise PlantInputError(f"valve input must be finite, got {u!r}")
        lim = self.params.valve_input_limit
        u = lim if u > lim else (-lim if u < -lim else u)
        n = max(1, math.ceil(dt / self.params.max_substep - 1e-9))
        h = dt / n
        k_m, x_e = self.environment(self.time)
        if not self.valve.static:
            self._step_spool(n, h, u, k_m, x_e)
            return
        self.spool = u
        x, v, pl, t = self.position, self.velocity, self.load_pressure, self.time
        f, sin, q_amp, w = self._deriv, math.sin, self._q_amp, self._omega_d
        hh, h6 = 0.5 * h, h / 6.0
        q0 = q_amp * sin(w * t)
        for _ in range(n):
            qm, q1 = q_amp * sin(w * (t + hh)), q_amp * sin(w * (t + h))
            b1, c1 = f(x, v, pl, u, q0, k_m, x_e)
            v2 = v + hh * b1
            b2, c2 = f(x + hh * v, v2, pl + hh * c1, u, qm, k_m, x_e)
            v3 = v + hh * b2
            b3, c3 = f(x + hh * v2, v3, pl + hh * c2, u, qm, k_m, x_e)
            v4 = v + h * b3
            b4, c4 = f(x + h * v3, v4, pl + h * c3, u, q1, k_m, x_e)
            x += h6 * (v + 2.0 * (v2 + v3) + v4)
            v += h6 * (b1 + 2.0 * (b2 + b3) + b4)
            pl += h6 * (c1 + 2.0 * (c2 + c3) + c4)
            t += h
            q0 = q1
        self.position, self.velocity, self.load_pressure, self.time = x, v, pl, t

    def _step_spool(self, n: int, h: float, u: float, k_m: float, x_e: float) -> None:
        """RK4 over (x, v, P_L, s, s') with the spool's second-order lag; the spool stops at its stroke."""
        vp = self.valve
        w2, c = vp.omega**2, 2.0 * vp.damping_ratio * vp.omega
        target = u + vp.null_bias
        lim = self.params.valve_input_limit
        x, v, pl, t, sp, sr = self.position, self.velocity, self.load_pressure, self.time, self.spool, self.spool_rate
        f, sin, q_amp, w = self._deriv, math.sin, self._q_amp, self._omega_d
        hh, h6 = 0.5 * h, h / 6.0
        for _ in range(n):
            q0, qm, q1 = q_amp * sin(w * t), q_amp * sin(w * (t + hh)), q_amp * sin(w * (t + h))
            a1 = w2 * (target - sp) - c * sr
            b1, c1 = f(x, v, pl, sp, q0, k_m, x_e)
            s2, r2, v2 = sp + hh * sr, sr + hh * a1, v + hh * b1
            a2 = w2 * (target - s2) - c * r2
            b2, c2 = f(x + hh * v, v2, pl + hh * c1, s2, qm, k_m, x_e)
            s3, r3, v3 = sp + hh * r2, sr + hh * a2, v + hh * b2
            a3 = w2 * (target - s3) - c * r3
            b3, c3 = f(x + hh * v2, v3, pl + hh * c2, s3, qm, k_m, x_e)
            s4, r4, v4 = sp + h * r3, sr + h * a3, v + h * b3
            a4 = w2 * (target - s4) - c * r4
            b4, c4 = f(x + h * v3, v4, pl + h * c3, s4, q1, k_m, x_e)
            x += h6 * (v + 2.0 * (v2 + v3) + v4)
            v += h6 * (b1 + 2.0 * (b2 + b3) + b4)
            pl += h6 * (c1 + 2.0 * (c2 + c3) + c4)
            sp += h6 * (sr + 2.0 * (r2 + r3) + r4)
            sr += h6 * (a1 + 2.0 * (a2 + a3) + a4)
            if sp > lim or sp < -lim:  # the spool at the end of its stroke
                sp = lim if sp > 0.0 else -lim
                sr = 0.0
            t += h
        self.position, self.velocity, self.load_pressure, self.time = x, v, pl, t
        self.spool, self.spool_rate = sp, sr

    # -- outputs -----------------------------------------------------------------------------
    def measure(self) -> SensorSample:
        """The sensor readings now, through the sensor models (core.bench.sensors; once per sample)."""
        p = self.params
        f1 = self.contact_force(self.position, self.time)
        mean = 0.5 * (p.supply_pressure + p.return_pressure)
        pa = mean + 0.5 * self.load_pressure
        pb = mean - 0.5 * self.load_pressure
        dt = 0.0 if self._measured_at is None else self.time - self._measured_at
        self._measured_at = self.time
        x, f1, pa, pb = self.sensors.measure(dt, self.position, f1, pa, pb)
        return SensorSample(self.time, x, f1, pa, pb)

    def peek(self) -> SensorSample:
        """What ``measure`` would read now, without advancing the sensors' noise and filters (a check)."""
        import copy

        saved = self.sensors, self._measured_at
        self.sensors = copy.deepcopy(saved[0])
        try:
            return self.measure()
        finally:
            self.sensors, self._measured_at = saved

    def truth(self) -> GroundTruth:
        """The true state now."""
        k_m, x_e = self.environment(self.time)
        acc, _ = self._deriv(self.position, self.velocity, self.load_pressure, 0.0, 0.0, k_m, x_e)
        f1 = k_m * (self.position - x_e) if self.position > x_e else 0.0
        return GroundTruth(self.time, self.position, self.velocity, acc, self.load_pressure, f1, k_m, x_e)

    def kinetic_energy(self) -> float:
        """1/2 m_p v^2."""
        return 0.5 * self.params.piston_mass * self.velocity**2
