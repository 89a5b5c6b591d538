"""Control-period stability limit of the discrete loop (E19), measured and fitted.

The RBF observer is a sampled-data design (core.control.position.observer: its error poles are the continuous ones mapped by
exp(s T)), so it is stable at any period; the classical law designs its gain for the period (core.control.position.loop_model:
the zero-order hold counted) and is refused where no gain keeps its margins. What is left is the paper's
backstepping, a continuous design run at T_s: above a period limit the loop limit-cycles (the valve command
chatters rail to rail). Measured by bisection on the ideal bench's constant-force case (criterion: std of the
step-to-step change of u over the last 0.3 s above 0.05 V, or a stop; ``python bench/period_limit.py``):

    l0 [rad/s]   k1, k2, k3            limit [ms]
    1000         1000, 1000, 1500      0.737
    250 / 500    1000, 1000, 1500      0.562 / 0.573
    2000 / 4000  1000, 1000, 1500      0.552 / 0.422
    1000         1000, 1000, 750/3000  0.914 / 0.407
    1000 / 500    500,  500,  750      1.24 / 1.22
    250           250,  250,  375      1.98
    1000         2000, 2000, 3000      0.289

Fit: T_max = 0.55 ms (1000 / sqrt(k1 k2))^0.43 (1500 / k3)^0.5 min(1, (2000 / l0)^0.4), at or below every row
within 1 %; we accept periods up to 90 % of it.
"""

from __future__ import annotations

import functools
import math
from typing import TYPE_CHECKING

from ..schema import ParameterError

if TYPE_CHECKING:  # the parameter sets are only read here: no import circle with params.check()
    from ..params import InnerParams, NominalParams, ObserverParams, OuterParams

MARGIN = 0.9


def control_period_limit(observer: ObserverParams, inner: InnerParams) -> float:
    """Largest control period (s) at which backstepping with these gains does not limit-cycle (inf for the
    classical law, which designs its gain for the period and is checked on its margins)."""
    if inner.resolved_law != "backstepping":
        return math.inf
    k = math.sqrt(inner.k_1 * inner.k_2)
    return (0.55e-3 * (1000.0 / k) ** 0.43 * (1500.0 / inner.k_3) ** 0.5
            * min(1.0, (2000.0 / observer.bandwidth) ** 0.4))


def check_control_period(period: float, observer: ObserverParams, inner: InnerParams) -> None:
    """Raise ParameterError if ``period`` exceeds MARGIN x the limit for these gains."""
    limit = MARGIN * control_period_limit(observer, inner)
    if period > limit:
        raise ParameterError(
            "control_period",
            f"{period * 1e3:.3g} ms is above the stability limit {limit * 1e3:.3g} ms of backstepping with "
            f"observer.bandwidth {observer.bandwidth:g} rad/s and inner.k_1/k_2/k_3 {inner.k_1:g}/{inner.k_2:g}/"
            f"{inner.k_3:g} 1/s; shorten the period or lower the gains (or use inner.law classical, designed for "
            "the period)",
        )


# Backstepping with a lagging valve (issue 14): the same criterion, bisection on the spool's natural frequency
# (valve.natural_frequency, zeta_v 0.7) at T_s = 0.2 ms, ideal sensors; it limit-cycles below:
#
#     l0 [rad/s]   k1, k2, k3            limit [Hz]
#     1000         1000, 1000, 1500      219-225
#     500          1000, 1000, 1500      148-152
#     1500         1000, 1000, 1500      252-259
#     1000         1000, 1000, 3000      245-252
#     1000          500,  500,  750      <= 103 (not measured lower)
#
# Fit: f_min = 225 Hz (l0 / 1000)^0.57 (sqrt(k1 k2) / 1000)^1.2 (k3 / 1500)^0.17, at or above every row;
# a valve must be at least f_min / MARGIN fast. The classical law is checked on its modelled margins instead.


def valve_frequency_limit(observer: ObserverParams, inner: InnerParams) -> float:
    """Slowest spool natural frequency (Hz) at which backstepping with these gains does not limit-cycle."""
    k = math.sqrt(inner.k_1 * inner.k_2)
    return 225.0 * (observer.bandwidth / 1000.0) ** 0.57 * (k / 1000.0) ** 1.2 * (inner.k_3 / 1500.0) ** 0.17


def check_valve(period: float, observer: ObserverParams, inner: InnerParams, valve_frequency: float,
                nominal: NominalParams | None = None) -> None:
    """Raise ParameterError if the position law would limit-cycle with a valve of ``valve_frequency`` (Hz):
    backstepping below its measured limit, the classical law with modelled margins below 6 dB / 30 deg."""
    if inner.resolved_law == "backstepping":
        if math.isinf(valve_frequency):
            return
        need = valve_frequency_limit(observer, inner) / MARGIN
        if valve_frequency < need:
            raise ParameterError(
                "inner.law",
                f"backstepping limit-cycles with a {valve_frequency:g} Hz servo valve (these gains need at least "
                f"{need:.0f} Hz: observer.bandwidth {observer.bandwidth:g} rad/s, inner.k_1/k_2/k_3 {inner.k_1:g}/"
                f"{inner.k_2:g}/{inner.k_3:g} 1/s); use inner.law classical (or auto with "
                "inner.valve_natural_frequency set) or lower the gains")
        return
    from dataclasses import replace

    from ..control.position.loop_model import (
        MIN_GAIN_MARGIN_DB,
        MIN_PHASE_MARGIN_DEG,
        ROBUST_GAIN_MARGIN_DB,
        ROBUST_PHASE_MARGIN_DEG,
        TARGET_GAIN_MARGIN_DB,
        TARGET_PHASE_MARGIN_DEG,
        automatic_design_status,
        classical_margins,
    )

    model = inner if valve_frequency == inner.valve_natural_frequency else replace(
        inner, valve_natural_frequency=valve_frequency)
    gain, kp, met = automatic_design_status(inner, period, nominal=nominal)
    if not met:
        valve = "a static valve" if math.isinf(inner.valve_natural_frequency) else \
            f"the modelled {inner.valve_natural_frequency:g} Hz valve"
        raise ParameterError(
            "inner.classical.position_integral",
            f"the automatic design finds no position gain that keeps {TARGET_GAIN_MARGIN_DB:g} dB / "
            f"{TARGET_PHASE_MARGIN_DEG:g} deg (and {ROBUST_GAIN_MARGIN_DB:g} dB / {ROBUST_PHASE_MARGIN_DEG:g} deg on the "
            f"mismatched plants) with inner.classical.position_integral {inner.classical.position_integral:g} rad/s, "
            f"inner.classical.pressure_highpass {inner.classical.pressure_highpass:g} rad/s and {valve} at T_s {period * 1e3:g} ms "
            "(a fast integral costs phase at the crossover); lower inner.classical.position_integral, or set "
            "inner.classical.position_gain and inner.classical.pressure_feedback yourself")
    m = classical_margins(model, period, gain, kp, nominal=nominal)
    if m.gain_margin_db < MIN_GAIN_MARGIN_DB or m.phase_margin_deg < MIN_PHASE_MARGIN_DEG:
        raise ParameterError(
            "inner.classical.position_gain",
            f"the classical position loop with K_x {gain:.0f} 1/s, k_p {kp:g} V/Pa and a "
            f"{valve_frequency:g} Hz valve has modelled margins {m.gain_margin_db:.1f} dB / {m.phase_margin_deg:.0f} deg "
            f"(at least {MIN_GAIN_MARGIN_DB:g} dB / {MIN_PHASE_MARGIN_DEG:g} deg are needed, or it rings and "
            "limit-cycles); lower inner.classical.position_gain or inner.classical.pressure_feedback (0 and -1: the automatic design)")


# The position command reaches the piston through the 4th-order critically damped command filter (E10), whose
# -3 dB point is omega_f sqrt(2^(1/4) - 1) = 0.435 omega_f (the measured position-loop bandwidth: 35 Hz at
# 500 rad/s, 44 Hz at 600). The scheduled law's force integral acts through it; with a quiet load cell it runs
# at outer.scheduled.integral_bandwidth, capped at the impedance bandwidth outer.scheduled.bandwidth, and near that point
# the force loop limit-cycles. Measured (ideal sensors, 4.4 sine max error, the integral uncapped): omega_f
# 500 rad/s (100 Hz valve) 0.006 N at 225 rad/s, 2.4 N at 250, 35 N at 300; 600 (150 Hz valve) 0.002 N at 250,
# 0.13 N at 275, 39 N at 400; 750 (static valve) 0.0001 N at 400, 42 N at 600; and the default 100 rad/s with
# omega_f 200: 2.1 N, 150: 19 N. With the cap, at omega_f 500: impedance 300 rad/s with the integral at 200
# 0.005 N, at 250 2.4 N; impedance 150 with the integral set to 1000 0.005 N. The check keeps the capped value
# below the -3 dB point, which refuses every setting measured to ring (and 225 at 500, 400 at 750, which held).
FILTER_3DB = math.sqrt(2.0**0.25 - 1.0)


def force_integral_limit(inner: InnerParams) -> float:
    """Fastest outer.scheduled.integral_bandwidth (rad/s) the scheduled law's force loop holds: the command filter's
    -3 dB bandwidth."""
    return FILTER_3DB * inner.command_filter_bandwidth


def check_force_integral(outer: OuterParams, inner: InnerParams) -> None:
    """Reject a scheduled-law force integral at or above the position command's -3 dB bandwidth. With a quiet
    load cell it runs at outer.scheduled.integral_bandwidth, capped at the impedance bandwidth outer.scheduled.bandwidth
    (core.control.force.scheduled.scheduled_bandwidths), so that capped value is what is checked."""
    from ..control.force.scheduled import scheduled_bandwidths

    limit = force_integral_limit(inner)
    quiet = scheduled_bandwidths(outer, 1.0)[1]
    if quiet >= limit:
        capped = outer.scheduled.integral_bandwidth > outer.scheduled.bandwidth
        name = "outer.scheduled.bandwidth" if capped else "outer.scheduled.integral_bandwidth"
        what = (f"outer.scheduled.integral_bandwidth {outer.scheduled.integral_bandwidth:g} rad/s capped at outer.scheduled.bandwidth "
                f"{outer.scheduled.bandwidth:g}" if capped else f"{outer.scheduled.integral_bandwidth:g} rad/s")
        raise ParameterError(
            name,
            f"{what} (the force integral's bandwidth with a quiet load cell) is at or above the position command's "
            f"-3 dB bandwidth, {limit:.0f} rad/s with inner.command_filter_bandwidth "
            f"{inner.command_filter_bandwidth:g} rad/s: the force loop limit-cycles there; lower "
            f"outer.scheduled.integral_bandwidth below {limit:.0f} rad/s or raise inner.command_filter_bandwidth")


@functools.lru_cache(maxsize=64)
def tracking_integral_limit(period: float, inner: InnerParams, nominal: NominalParams | None = None) -> float:
    """Fastest outer.hold.tracking_bandwidth (rad/s): the position loop's bandwidth, the classical law's
    modelled gain crossover (core.control.position.loop_model) or, for backstepping, the command filter's -3 dB bandwidth
    (cached: the design behind it takes ~0.1 s and a configuration is checked at every load and live change)."""
    limit = force_integral_limit(inner)
    if inner.resolved_law == "classical":
        from ..control.position.loop_model import automatic_design, classical_margins

        design = automatic_design(inner, period, nominal=nominal)
        crossover = classical_margins(inner, period, *design, nominal=nominal).crossover_rad_s
        if math.isfinite(crossover):
            limit = min(limit, crossover)
    return limit


def check_tracking_integral(period: float, outer: OuterParams, inner: InnerParams,
                            nominal: NominalParams | None = None) -> None:
    """Reject a tracking integral at or above the position loop's bandwidth. It closes a first-order loop of
    bandwidth w_x around the position loop, which rings as w_x nears that loop's crossover. Measured (R1 + 100 Hz
    valve, modelled crossover 97 rad/s, 4.1 steady state, 2 seeds): 50 rad/s 0.021 N, 100 0.024 N, 200 0.036 N,
    400 6.0 N, 800 9.2 N."""
    if outer.hold.tracking_bandwidth <= 0.0:
        return
    limit = tracking_integral_limit(period, inner, nominal)
    if outer.hold.tracking_bandwidth >= limit:
        raise ParameterError(
            "outer.hold.tracking_bandwidth",
            f"{outer.hold.tracking_bandwidth:g} rad/s is at or above the position loop's bandwidth, {limit:.0f} "
            f"rad/s (inner.law {inner.resolved_law}, control period {period * 1e3:g} ms): the tracking integral rings "
            f"there; lower outer.hold.tracking_bandwidth below {limit:.0f} rad/s (the realistic profile: 20)")


MIN_DAMPING_RATIO = 0.1


def check_damping(outer: OuterParams, stiffness: float) -> None:
    """Reject impedance damping below a floor for the stiffness estimate: the fixed law's
    m_d e'' + B_d e' + (K_d + K_m) e = ... needs zeta = B_d / (2 sqrt(m_d (K_d + K_m))) >= 0.1,
    and the variable law's B_i is its damping whenever it does not switch."""
    from ..control.force.damping import DAMPING_LAWS

    law = DAMPING_LAWS.get(outer.damping_mode)
    if law is None:  # a law that schedules its own damping (scheduled)
        return
    k = outer.impedance.stiffness + stiffness
    floor = 2.0 * MIN_DAMPING_RATIO * math.sqrt(outer.impedance.mass * k)
    value = law.floor_value(outer)
    if value < floor:
        raise ParameterError(
            f"outer.{law.floor_parameter}",
            f"{value:g} N s/m gives a damping ratio below {MIN_DAMPING_RATIO} with m_d = {outer.impedance.mass:g} kg "
            f"and K_d + K_m_hat = {k:.0f} N/m; raise it to at least {floor:.0f} N s/m or lower outer.impedance.mass",
        )


def check_force_law(period: float, outer: OuterParams, inner: InnerParams, stiffness: float,
                    nominal: NominalParams | None = None) -> None:
    """The checks of the force law ``outer.damping_mode`` names: the paper's laws their damping floor (at the
    stiffness estimate ``stiffness``), the scheduled law its force and tracking integrals."""
    from ..control.force.controller import FORCE_LAWS

    if FORCE_LAWS[outer.damping_mode].name == "paper":
        check_damping(outer, stiffness)
    else:
        check_force_integral(outer, inner)
        check_tracking_integral(period, outer, inner, nominal)
