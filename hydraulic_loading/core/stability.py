"""Control-period stability limit of the discrete loop (E19), measured and fitted.

Above a period limit the sampled loop (Euler observer + backstepping + ZOH valve) limit-cycles:
the valve command chatters rail to rail. Measured by bisection on the constant-force case
(criterion: std of the step-to-step change of u over the last 0.3 s above 0.05 V):

    l0 [rad/s]   k1, k2, k3            limit [ms]
    1000         1000, 1000, 1500      0.341
    500          1000, 1000, 1500      0.564
    2000         1000, 1000, 1500      0.229
    1000         1000, 1000, 3000      0.341   (k3 does not matter)
    1000          500,  500,  750      0.444
    500           500,  500,  750      0.659

Fit: T_max = 0.341 ms (1000 / l0)^0.65 (1000 / sqrt(k1 k2))^0.38, within 10 % of every row;
we accept periods up to 90 % of it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from .schema import ParameterError

if TYPE_CHECKING:  # the parameter sets are only read here: no import circle with params.check()
    from .params import InnerParams, ObserverParams, OuterParams

MARGIN = 0.9


def control_period_limit(observer: ObserverParams, inner: InnerParams) -> float:
    """Largest control period (s) at which the loop with these gains does not limit-cycle."""
    k = math.sqrt(inner.k_1 * inner.k_2)
    return 0.341e-3 * (1000.0 / observer.bandwidth) ** 0.65 * (1000.0 / k) ** 0.38


def check_control_period(period: float, observer: ObserverParams, inner: InnerParams) -> None:
    """Raise ParameterError if ``period`` exceeds MARGIN x the limit for these gains."""
    limit = MARGIN * control_period_limit(observer, inner)
    if period > limit:
        raise ParameterError(
            "control_period",
            f"{period * 1e3:.3g} ms is above the stability limit {limit * 1e3:.3g} ms for observer.bandwidth "
            f"{observer.bandwidth:g} rad/s and inner.k_1/k_2 {inner.k_1:g}/{inner.k_2:g} 1/s; "
            "shorten the period or lower the bandwidth and gains",
        )


MIN_DAMPING_RATIO = 0.1


def check_damping(outer: OuterParams, stiffness: float) -> None:
    """Reject impedance damping below a floor for the stiffness estimate: the fixed law's
    m_d e'' + B_d e' + (K_d + K_m) e = ... needs zeta = B_d / (2 sqrt(m_d (K_d + K_m))) >= 0.1,
    and the variable law's B_i is its damping whenever it does not switch."""
    k = outer.impedance_stiffness + stiffness
    floor = 2.0 * MIN_DAMPING_RATIO * math.sqrt(outer.impedance_mass * k)
    for name, value, used in (("impedance_damping", outer.impedance_damping, outer.damping_mode == "fixed"),
                              ("damping_initial", outer.damping_initial, outer.damping_mode == "variable")):
        if used and value < floor:
            raise ParameterError(
                f"outer.{name}",
                f"{value:g} N s/m gives a damping ratio below {MIN_DAMPING_RATIO} with m_d = {outer.impedance_mass:g} kg "
                f"and K_d + K_m_hat = {k:.0f} N/m; raise it to at least {floor:.0f} N s/m or lower outer.impedance_mass",
            )
