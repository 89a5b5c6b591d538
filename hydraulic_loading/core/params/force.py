"""Parameters of the force loop (``outer.*``), grouped: the shell's own, the tare, each law's, the static hold and
the cyclic compensation. Eqs. (28)-(31), (38)-(39) of the paper; the scheduled law is ours."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..schema import group, param


@dataclass(frozen=True)
class TareParams:
    """The load-cell tare (``outer.tare.*``)."""

    time: float = param(1.0, "offset and sigma_F measured in free space, at most this long (0: no tare)", "s", 0.0, 1e3)
    noise_floor: float = param(0.0, "sigma_F is never taken below this (a known load-cell noise)", "N", 0.0, 1e3)


@dataclass(frozen=True)
class ImpedanceParams:
    """The paper's target impedance, eq. (28) (``outer.impedance.*``; the fixed law's B_d)."""

    mass: float = param(50.0, "m_d, eq. (28)", "kg", 1e-3, 1e6)
    damping: float = param(5000.0, "B_d for the fixed law, eq. (28)", "N s/m", 0.0, 1e8)
    stiffness: float = param(1000.0, "K_d, eq. (28)", "N/m", 0.0, 1e8)


@dataclass(frozen=True)
class VariableDampingParams:
    """The paper's variable damping, eqs. (38)-(39) (``outer.variable.*``)."""

    initial: float = param(1000.0, "B_i, eq. (38)", "N s/m", 0.0, 1e8)
    range: float = param(2e5, "B_h, eq. (38)", "N s/m", 0.0, 1e9)
    sigma: float = param(100.0, "sigma, eq. (38)", "N^2", 1e-6, 1e9)
    rate_threshold: float = param(200.0, "D_max, eq. (39): switch on |dF_E/dt| (E14)", "N/s", 0.0, 1e9)
    rate_sigmas: float = param(
        5.0, "the switch (39) also needs |dF_E/dt| above this many sigmas of its noise (0: as published)", "", 0.0, 1e3)


@dataclass(frozen=True)
class ScheduledParams:
    """Our scheduled law (``outer.scheduled.*``): the impedance from K_m_hat, the force integral, the approach."""

    bandwidth: float = param(150.0, "impedance bandwidth w_i; m_d = K_m_hat / w_i^2, B_d = 2 zeta K_m_hat / w_i",
                             "rad/s", 1.0, 1e4)
    damping_ratio: float = param(1.0, "damping ratio zeta of the force-error dynamics", "", 0.05, 10.0)
    integral_bandwidth: float = param(
        100.0, "bandwidth of the integral on F_E, noise-scheduled, at most the impedance bandwidth", "rad/s", 0.0, 1e4)
    noise_reference: float = param(
        0.27, "above this load-cell noise sigma_F the bandwidths fall as 1/sigma_F (inf: never)", "N", 1e-6, math.inf)
    force_sensor_bandwidth: float = param(
        math.inf, "the controller's model of its load cell's -3 dB bandwidth (inf: none)", "Hz", 1.0, math.inf)
    approach_speed: float = param(
        1.0, "the position command moves no faster than this (valve top speed ~1.15 m/s)", "m/s", 1e-4, 10.0)
    loading_speed: float = param(
        math.inf, "in contact the command moves no faster than this either (inf: approach_speed alone)", "m/s", 1e-4,
        math.inf)
    approach_deceleration: float = param(
        40.0, "the command brakes at most this hard where it nears its target", "m/s^2", 1e-3, 1e5)


@dataclass(frozen=True)
class HoldParams:
    """The static hold (``outer.hold.*``): when it begins, and what the scheduled law does in it."""

    time: float = param(
        0.5, "a static hold begins once the reference is unchanged and the force settled this long (inf: never)",
        "s", 0.0, math.inf)
    band: float = param(2.0, "|F_E| settles within this (at least 4 sigma_F); the force integral runs within it too",
                        "N", 0.0, 1e6)
    bandwidth_scale: float = param(
        1.0, "scheduled: in a static programme the impedance and integral bandwidths times this (1: unchanged)",
        "", 1e-3, 1.0)
    tracking_bandwidth: float = param(
        0.0, "scheduled: w_x, in a static hold, integral of the piston's deviation from its target (0: none)",
        "rad/s", 0.0, 1e3)


@dataclass(frozen=True)
class HarmonicParams:
    """The scheduled law's cyclic compensation of a sine programme (``outer.harmonic.*``)."""

    gain: float = param(5.0, "gamma, its learning rate (0: off)", "1/s", 0.0, 100.0)
    tracking_gain: float = param(
        math.inf, "gamma_t, the floor its rate falls to once converged (inf: gamma throughout)", "1/s", 0.0, math.inf)
    adaptive_floor: bool = param(True, "raise the floor while the periodic error moves")
    count: int = param(1, "harmonics of the sine it learns (1: the fundamental)", "", 0, 10)


@dataclass(frozen=True)
class OuterParams:
    """The force loop, eqs. (28)-(31), (38)-(39): the law, and one group per concern."""

    damping_mode: str = param(
        "scheduled", "force law: fixed or variable damping (eqs. 38-39) as the paper, or scheduled (ours)", "",
        choices=("fixed", "variable", "scheduled"))
    initial_state: str = param(
        "measured", "impedance state at start and reset: measured (bumpless, from the piston) or reference (e(0) = 0)",
        "", choices=("measured", "reference"))
    error_rate_time_constant: float = param(1e-3, "time constant of the filtered derivative of F_E", "s", 0.0, 1.0)
    reference_feedforward: bool = param(
        True, "scheduled: feed the load programme's derivatives forward (false: a reference streamed live)")
    tare: TareParams = group(TareParams, "the load-cell tare")
    impedance: ImpedanceParams = group(ImpedanceParams, "the paper's target impedance, eq. (28)")
    variable: VariableDampingParams = group(VariableDampingParams, "the paper's variable damping, eqs. (38)-(39)")
    scheduled: ScheduledParams = group(ScheduledParams, "our scheduled law")
    hold: HoldParams = group(HoldParams, "the static hold")
    harmonic: HarmonicParams = group(HarmonicParams, "the cyclic compensation of a sine programme")
