"""Classical servo-hydraulic position loop for a real (lagging) servo valve (issue 14, ours).

What industrial test controllers do, written on the controller's nominal model (7) (beta_1, beta_2, p_1):

    e      = x_c - x_p
    U_ff   = [beta_1 x_c' + (beta_2 + beta_1 c_1) x_c'' + (1 + beta_2 c_1 + beta_1 c_2) x_c'''
              + (c_1 + beta_2 c_2) x_c''''] / p_1        model (7) inverted, times the spool lag's inverse
              c_1 = 2 zeta_v / omega_v + T / 2,  c_2 = 1 / omega_v^2   (T/2: the zero-order hold)
    U_fb   = (beta_1 / p_1) K_x (e + w_i int e)         velocity demand as flow (beta_1/p_1 ~ A_p/k_t)
    U_ad   = (beta_1 / p_1) (theta_v x_c' + theta_p P_L / P_s)     adapted feed-forward corrections
    theta' = gamma_ff [x_c', P_L / P_s] e,  |theta_i| <= 0.5          (gradient, projection; gamma_ff 0 by default,
                                                                      1000 on the lagging-valve profiles; given at
                                                                      T_s = 0.2 ms, scaled by 0.2 ms / T_s above it)
    u      = (U_ff + U_fb + U_ad - k_p sqrt(P_s) HP(P_L - (m_p x_c'' + B_p x_c') / A_p)) / sqrt(P_s - sign P_L)
             HP = s / (s + w_hp): the pressure feedback acts on what the commanded motion does not explain;
             it is a flow demand like the rest (k_p in V/Pa at P_L = 0), so the root's branch is the one the
             valve takes (added after the inversion it flipped u's sign near the reversals under load and got
             the other branch's gain: ideal bench, 4.4 max 0.0045 -> 0.001 N, 4.3 0.105 -> 0.083 %)

The feed-forward makes x_p follow x_c through the hydraulics and the spool lag; the adapted terms learn
what the nominal model misses in proportion to velocity (a flow-gain error, the spring's compression
flow) and to load pressure (leakage); the feedback corrects the rest, so its gain K_x can stay where the
valve allows (margins in core.control.position.loop_model; ``position_gain = 0`` and ``pressure_feedback < 0`` pick the
pair with the largest K_x at 12 dB / 65 deg modelled margins). The high-passed load-pressure feedback
adds hydraulic damping (it acts as leakage at the resonance, zero static stiffness loss); fed the
pressure the commanded acceleration needs, it no longer fights the motion (measured: first-contact
overshoot 0.22 % -> 0.024 %, a force step's 0.54 % -> 0.038 %). The integral (w_i) rejects the slow flow
disturbance on the LVDT, which is some twenty times less noisy in force units than the load cell, so the
outer force loop can be slow and pass less load-cell noise; it stops while the valve saturates and while the
shaped command travels faster than ``integral_speed_limit`` (the approach, whose lag it would otherwise
wind up into the first contact: R1, 150 Hz valve, 4 seeds, first-contact overshoot 0.086 % -> 0.016 %) or
accelerates harder than ``integral_acceleration_limit`` (braking at the end of a rise, where the piston still
catches up the lag of a valve weaker than the model: R1 + 100 Hz, valve gain x0.8, 10 seeds, 4.1 overshoot
0.233 % -> 0.164 %).
The observer's estimates are not used: the law needs only x_p and P_L, which
makes it robust to the valve lag the observer's model does not know."""

from __future__ import annotations

import math

from ...params import InnerParams, NominalParams
from .command import CommandFilter
from .law import ControllerInputError, ValveCommand, load_flow_voltage
from .loop_model import automatic_design
from .observer import StateEstimate, load_flow_input

ADAPTATION_DESIGN_PERIOD = 2e-4  # s: the period gamma_ff is given at (the paper's T_s)


class ClassicalPositionController:
    """``step(dt, position, estimate, raw_command, load_pressure, feedforward)`` -> ValveCommand
    (the same interface as the backstepping controller; the estimate is not used)."""

    def __init__(self, params: InnerParams, period: float = 2e-4, nominal: NominalParams | None = None) -> None:
        self.filter = CommandFilter(params.command_filter_bandwidth, 0.0)
        self.integral = 0.0  # K_x K_i int e dt, the integral's velocity demand, m/s (kept across gain changes)
        self.pressure_lowpass = 0.0
        self.theta_velocity = 0.0  # theta_v: relative correction of the velocity feed-forward
        self.theta_pressure = 0.0  # theta_p: velocity demand per P_L / P_s (leakage), m/s
        self._first = True
        self._period = period
        self.params = params
        self.nominal = nominal or NominalParams()
        self._configure()

    def _configure(self) -> None:
        p = self.params
        nm = self.nominal
        self.gain, self.pressure_gain = automatic_design(p, self._period, nominal=nm)
        if math.isinf(p.valve_natural_frequency):
            c1, c2 = 0.0, 0.0
        else:
            w = 2.0 * math.pi * p.valve_natural_frequency
            c1, c2 = 2.0 * p.valve_damping_ratio / w, 1.0 / (w * w)
        c1 += 0.5 * self._period + p.classical.feedforward_extra_lead  # the zero-order hold's lag, from the period
        b1, b2, p1 = nm.beta_1, nm.beta_2, nm.input_gain
        self._ff = (b1 / p1, (b2 + b1 * c1) / p1, (1.0 + b2 * c1 + b1 * c2) / p1, (c1 + b2 * c2) / p1)
        self._fb = b1 / p1
        self._inertia = nm.piston_mass / nm.piston_area  # m_p / A_p
        self._drag = b2 * nm.piston_mass / nm.piston_area  # B_p / A_p, with B_p / m_p ~ beta_2
        w = p.command_filter_bandwidth  # the 4th derivative of x_c from the filter's own equation
        self._filter_gains = (w**4, 4 * w**3, 6 * w * w, 4 * w)
        self._highpass = 1.0 - math.exp(-p.classical.pressure_highpass * self._period)  # the pressure low-pass, per period
        # gamma_ff is given at the design period; the error it learns from lags the command by the loop's delay,
        # which grows with T_s, so a longer period adapts slower: bandwidth x delay stays as designed
        self._adaptation = p.classical.feedforward_adaptation * min(1.0, ADAPTATION_DESIGN_PERIOD / self._period)
        self._root_supply = math.sqrt(nm.supply_pressure)  # k_p (V/Pa at P_L = 0) as a flow demand

    def set_nominal(self, nominal: NominalParams) -> None:
        """A new nominal model at a step boundary (the gains are designed again for it)."""
        self.nominal = nominal
        self._configure()

    def set_params(self, params: InnerParams) -> None:
        """New gains at a step boundary; the integral and the filters keep their state (bumpless)."""
        self.params = params
        self._configure()
        if params.command_filter_bandwidth != self.filter.bandwidth:
            self.filter.set_bandwidth(params.command_filter_bandwidth)

    def step(
        self, dt: float, position: float, estimate: StateEstimate | None, raw_command: float, load_pressure: float,
        feedforward: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ) -> ValveCommand:
        if not (math.isfinite(position) and math.isfinite(raw_command) and math.isfinite(load_pressure)):
            raise ControllerInputError(
                f"non-finite controller input: x_p={position!r}, x_c={raw_command!r}, P_L={load_pressure!r}")
        p = self.params
        if dt != self._period:
            self._period = dt
            self._configure()
        if self._first:
            self.filter.state = [position, 0.0, 0.0, 0.0]
            self.pressure_lowpass = load_pressure
            self._first = False
        r1, r2, r3 = feedforward
        xc, xc1, xc2, xc3 = self.filter.step(dt, raw_command, r1, r2, r3)
        g4, g3, g2, g1 = self._filter_gains
        xc4 = g4 * (raw_command - xc) + g3 * (r1 - xc1) + g2 * (r2 - xc2) + g1 * (r3 - xc3)
        f = self._ff
        big_u = f[0] * xc1 + f[1] * xc2 + f[2] * xc3 + f[3] * xc4
        e = xc - position  # x_c at t_k+1: where the piston must be when u_k has acted
        ps = self.nominal.supply_pressure
        big_u += self._fb * (self.gain * e + self.integral + self.theta_velocity * xc1
                             + self.theta_pressure * load_pressure / ps)
        # pressure feedback on what the command does not explain: the piston's own inertia and drag,
        # (m x_c'' + B x_c') / A, is fed forward, so the feedback damps deviations and does not fight the motion
        p_dev = load_pressure - self._inertia * xc2 - self._drag * xc1
        self.pressure_lowpass += self._highpass * (p_dev - self.pressure_lowpass)
        big_u -= self.pressure_gain * (p_dev - self.pressure_lowpass) * self._root_supply
        u = load_flow_voltage(big_u, load_pressure, self.nominal.supply_pressure)
        lim = p.valve_input_limit
        saturated = abs(u) > lim
        if saturated:
            u = lim if u > 0 else -lim
        if not saturated or (e > 0.0) != (u > 0.0):  # conditional integration: no wind-up
            # not in travel (the approach) nor braking or speeding up at its ends: no wind-up on the lag
            if abs(xc1) <= p.classical.integral_speed_limit and abs(xc2) <= p.classical.integral_acceleration_limit:
                self.integral += dt * self.gain * p.classical.position_integral * e
            g = dt * self._adaptation * e
            self.theta_velocity = min(0.5, max(-0.5, self.theta_velocity + g * xc1))
            self.theta_pressure = min(0.5, max(-0.5, self.theta_pressure + g * load_pressure / ps))
        return ValveCommand(u, load_flow_input(u, load_pressure, self.nominal.supply_pressure), saturated, xc, xc1)
