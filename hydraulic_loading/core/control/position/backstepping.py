"""Inner position loop: adaptive backstepping with discontinuous projection, eqs. (10)-(12), (18)-(25).

Certainty-equivalence form (E8): the observer's x2_hat, x3_hat stand in for the unmeasured states
and the observer's own derivative estimates stand in for theirs, so no numerical differentiation
is needed. With (x_c, x_c', x_c'', x_c''') from the command filter:

    z1 = x_p - x_c                          alpha1  = x_c' - k1 z1                      (18), (19)
    z2 = x2_hat - alpha1                    alpha1' = x_c'' - k1 (x2_hat - x_c')
    z3 = x3_hat - alpha2                    alpha2  = alpha1' - k2 z2                   (20), (21)
    alpha1'' = x_c''' - k1 (x3_hat - x_c'')    alpha2' = alpha1'' - k2 (x3_hat - alpha1')
    U_p = -beta_hat^T psi_pd - k3 z3 - Delta1_hat + alpha2',   psi_pd = [-x_c', -x_c'']   (23), E8
    u   = (U_p / p1) / sqrt(P_s - sign(u) P_L),  limited to +-u_max
    beta_hat'   = +Proj(Gamma psi_pd z3)   (E7: plus sign)     Delta1_hat' = lambda_1 z3   (25)

The projection (10) is applied in discrete time by holding each estimate on its bound when the
update points outward: it never leaves [beta_min, beta_max].
"""

from __future__ import annotations

import math

from ...params import InnerParams, NominalParams
from .command import CommandFilter
from .law import ControllerInputError, ValveCommand, load_flow_voltage, project
from .observer import StateEstimate, load_flow_input


class BacksteppingController:
    """``step(dt, position, estimate, raw_command, load_pressure)`` -> ValveCommand.

    The command filter starts at the first measured position, at rest.
    """

    def __init__(self, params: InnerParams, nominal: NominalParams | None = None) -> None:
        self.params = params
        self.nominal = nominal or NominalParams()
        self.beta_1 = params.beta_1_initial
        self.beta_2 = params.beta_2_initial
        self.delta_1 = 0.0
        self.filter = CommandFilter(params.command_filter_bandwidth, 0.0)
        self._first = True

    def set_nominal(self, nominal: NominalParams) -> None:
        """A new nominal model (p_1, P_s) at a step boundary."""
        self.nominal = nominal

    def set_params(self, params: InnerParams) -> None:
        """New gains and bounds at a step boundary; the adapted estimates are kept (re-projected)."""
        self.params = params
        self.beta_1 = project(self.beta_1, params.beta_1_min, params.beta_1_max)
        self.beta_2 = project(self.beta_2, params.beta_2_min, params.beta_2_max)
        if params.command_filter_bandwidth != self.filter.bandwidth:
            self.filter.set_bandwidth(params.command_filter_bandwidth)

    def step(
        self, dt: float, position: float, estimate: StateEstimate, raw_command: float, load_pressure: float,
        feedforward: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ) -> ValveCommand:
        """One control step: shape the command (with the outer loop's derivative feed-forward of r,
        if it has one), compute the valve voltage, adapt."""
        x2, x3 = estimate.velocity, estimate.acceleration
        if not (
            math.isfinite(position) and math.isfinite(x2) and math.isfinite(x3)
            and math.isfinite(raw_command) and math.isfinite(load_pressure)
        ):
            raise ControllerInputError(
                f"non-finite controller input: x_p={position!r}, x2_hat={x2!r}, x3_hat={x3!r}, "
                f"x_c={raw_command!r}, P_L={load_pressure!r}"
            )
        p = self.params
        if self._first:  # the shaped command starts where the piston is, at rest
            self.filter.state = [position, 0.0, 0.0, 0.0]
            self._first = False
        xc, xc1, xc2, xc3 = self.filter.step(dt, raw_command, *feedforward)
        k1, k2, k3 = p.k_1, p.k_2, p.k_3
        z1 = position - xc
        a1 = xc1 - k1 * z1
        z2 = x2 - a1
        a1d = xc2 - k1 * (x2 - xc1)
        a2 = a1d - k2 * z2
        z3 = x3 - a2
        a1dd = xc3 - k1 * (x3 - xc2)
        a2d = a1dd - k2 * (x3 - a1d)
        u_p = self.beta_1 * xc1 + self.beta_2 * xc2 - k3 * z3 - self.delta_1 + a2d
        big_u = u_p / self.nominal.input_gain
        u = load_flow_voltage(big_u, load_pressure, self.nominal.supply_pressure)
        lim = p.valve_input_limit
        saturated = abs(u) > lim
        if saturated:
            u = lim if u > 0 else -lim
        # adaptation (25) with projection (10); psi_pd = [-x_c', -x_c'']
        self.beta_1 = project(self.beta_1 + dt * p.gamma_1 * (-xc1) * z3, p.beta_1_min, p.beta_1_max)
        self.beta_2 = project(self.beta_2 + dt * p.gamma_2 * (-xc2) * z3, p.beta_2_min, p.beta_2_max)
        self.delta_1 += dt * p.lambda_1 * z3
        return ValveCommand(u, load_flow_input(u, load_pressure, self.nominal.supply_pressure), saturated, xc, xc1)
