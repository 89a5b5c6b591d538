"""Parameters of the controllers: the observer, the position law, the environment estimator, the force law and
the load programme. Symbols and equation numbers refer to the seed paper; ERRATA items are cited as E<n>."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..schema import group, param
from .bench import PlantParams

_NOMINAL = PlantParams()
_NOMINAL_BETA = _NOMINAL.nominal_beta()


@dataclass(frozen=True)
class NominalParams:
    """The controllers' one nominal model of the plant, model (7): the observer and both position laws use it."""

    input_gain: float = param(_NOMINAL.input_gain(), "p_1, nominal valve input gain of model (7)", "m/(s^3 V sqrt(Pa))",
                              1e-6, 1e6)
    supply_pressure: float = param(10e6, "P_s known to the controllers (U of the applied u)", "Pa", 1e5, 1e8)
    beta_1: float = param(_NOMINAL_BETA[0], "beta_1 of model (7) (the observer's network corrects it)", "1/s^2", 0.0, 1e8)
    beta_2: float = param(_NOMINAL_BETA[1], "beta_2 of model (7) (E2)", "1/s", 0.0, 1e6)
    piston_area: float = param(4.71e-4, "A_p (the classical law's load pressure from acceleration)", "m^2", 1e-6, 1.0)
    piston_mass: float = param(10.0, "m_p", "kg", 0.1, 1e4)


@dataclass(frozen=True)
class ObserverParams:
    """RBF neural-network state observer, eqs. (13)-(17), E5-E6."""

    bandwidth: float = param(1000.0, "l_0, observer bandwidth (section 4); error poles at (s + l_0)^3", "rad/s", 1.0, 1e5)
    omega_1: float = param(3.0, "omega_1 of eq. (13)", "", 0.0, 100.0)
    omega_2: float = param(3.0, "omega_2 of eq. (13)", "", 0.0, 100.0)
    omega_3: float = param(1.0, "omega_3 of eq. (13)", "", 0.0, 100.0)
    velocity_range: float = param(1.2, "RBF centres span +-this piston velocity", "m/s", 1e-3, 100.0)
    acceleration_range: float = param(200.0, "RBF centres span +-this piston acceleration", "m/s^2", 1e-3, 1e5)
    nodes_per_axis: int = param(3, "RBF centres per input axis (grid over velocity x acceleration)", "", 1, 15)
    learning_rate_scale: float = param(
        0.05, "eta_1 / l_0^4 (eq. 17); the integral loop is stable below ~0.9", "", 0.0, 0.8
    )
    leakage_rate: float = param(1000.0, "rho_1, sigma-modification of eq. (17)", "1/(m s)", 0.0, 1e9)


@dataclass(frozen=True)
class ClassicalParams:
    """Our classical position law for a lagging valve (``inner.classical.*``): a P + I loop on the LVDT, the
    model-inverse feed-forward and the high-passed load-pressure feedback."""

    position_gain: float = param(
        0.0, "K_x, position-loop gain (0: designed for 12 dB / 65 deg margins)", "1/s", 0.0, 1e4)
    feedforward_extra_lead: float = param(
        0.0, "feed-forward lead beyond the zero-order hold's T/2 (e.g. the sensors' lag)", "s", 0.0, 0.01)
    feedforward_adaptation: float = param(
        0.0, "gamma_ff, feed-forward adaptation rate at T_s 0.2 ms, scaled by 0.2 ms / T_s above it (0: fixed)",
        "1/(m s)", 0.0, 5e4)
    position_integral: float = param(
        10.0, "w_i, integral corner of the position loop (0: none)", "rad/s", 0.0, 1e3)
    integral_speed_limit: float = param(
        0.5, "the position integral holds while the command moves faster (inf: never)", "m/s", 0.0, math.inf)
    integral_acceleration_limit: float = param(
        20.0, "the position integral holds while the command accelerates harder (inf: never)",
        "m/s^2", 0.0, math.inf)
    pressure_feedback: float = param(
        -1.0, "k_p, high-passed load-pressure feedback (< 0: designed with position_gain)",
        "V/Pa", -1.0, 1e-4)
    pressure_highpass: float = param(150.0, "w_hp, corner of the load-pressure feedback's high-pass",
                                     "rad/s", 0.01, 1e4)


@dataclass(frozen=True)
class InnerParams:
    """The position controller (``inner.*``): adaptive backstepping, eqs. (18)-(25), E7-E10, gains of section 4, and
    our classical law (``inner.classical.*``); the command filter, the valve limit and the valve model are shared."""

    k_1: float = param(1000.0, "k_1, eq. (19)", "1/s", 1.0, 1e5)
    k_2: float = param(1000.0, "k_2, eq. (20)", "1/s", 1.0, 1e5)
    k_3: float = param(1500.0, "k_3, eq. (23)", "1/s", 1.0, 1e5)
    beta_1_min: float = param(1e4, "lower bound of beta_1 (section 4)", "1/s^2", 0.0, 1e8)
    beta_1_max: float = param(1e6, "upper bound of beta_1", "1/s^2", 0.0, 1e8)
    beta_2_min: float = param(1e2, "lower bound of beta_2", "1/s", 0.0, 1e8)
    beta_2_max: float = param(5e5, "upper bound of beta_2", "1/s", 0.0, 1e8)
    beta_1_initial: float = param(1e5, "beta_1_hat(0)", "1/s^2", 0.0, 1e8)
    beta_2_initial: float = param(1e3, "beta_2_hat(0)", "1/s", 0.0, 1e8)
    gamma_1: float = param(5e-3, "adaptation rate of beta_1 (Gamma, E7)", "", 0.0, 1e6)
    gamma_2: float = param(1e-2, "adaptation rate of beta_2 (Gamma, E7)", "", 0.0, 1e6)
    lambda_1: float = param(8e-5, "lambda_1, adaptation rate of Delta_1_hat (eq. 25)", "1/s", 0.0, 1e6)
    valve_input_limit: float = param(10.0, "|u| limit of the valve command", "V", 0.1, 100.0)
    command_filter_bandwidth: float = param(
        750.0, "omega_f of the 4th-order critically damped command filter making x_c C^3 (E10)", "rad/s", 1.0, 1e5
    )
    law: str = param(
        "auto", "position law: backstepping (eqs. 18-25), classical (ours, for a lagging valve), auto (by the valve model)",
        "", choices=("auto", "backstepping", "classical"))
    valve_natural_frequency: float = param(
        math.inf, "the controller's model of the servo valve: spool natural frequency (data sheet; inf: static)",
        "Hz", 1.0, math.inf)
    valve_damping_ratio: float = param(0.7, "the controller's model of the servo valve: spool damping ratio", "",
                                       0.05, 5.0)
    classical: ClassicalParams = group(ClassicalParams, "our classical law for a lagging valve")

    @property
    def resolved_law(self) -> str:
        """backstepping or classical (``auto``: backstepping for a static valve model)."""
        if self.law != "auto":
            return self.law
        return "backstepping" if math.isinf(self.valve_natural_frequency) else "classical"


@dataclass(frozen=True)
class EstimatorParams:
    """Environment estimator, eq. (34), gated on contact (E12)."""

    gamma_3: float = param(5e-5, "gamma_3 of eq. (34)", "", 1e-12, 1e6)
    gamma_4: float = param(0.5, "gamma_4 of eq. (34)", "", 1e-12, 1e6)
    initial_stiffness: float = param(2.0e4, "K_m_hat(0) (section 4: true 23 077)", "N/m", 1.0, 1e10)
    initial_contact_position: float = param(0.095, "x_e_hat(0)", "m", -1.0, 1.0)
    stiffness_min: float = param(1e2, "lower bound of K_m_hat", "N/m", 1e-3, 1e10)
    stiffness_max: float = param(1e8, "upper bound of K_m_hat", "N/m", 1e-3, 1e10)
    contact_force_threshold: float = param(1.0, "contact: the tared force must exceed this (and contact_sigmas "
                                           "sigma_F) for the estimator to run (E12)", "N", 0.0, 1e4)
    contact_sigmas: float = param(
        5.0, "contact: threshold in units of the measured load-cell noise sigma_F (0: the paper's fixed one)",
        "", 0.0, 1e3)
    contact_persistence: int = param(3, "contact: samples in a row beyond the threshold to enter / leave contact",
                                     "", 1, 10**4)
    method: str = param(
        "auto", "gradient: eq. (34); rls: recursive least squares; auto: (34) for fixed/variable, rls for scheduled",
        choices=("auto", "gradient", "rls"),
    )
    rls_memory: float = param(0.5, "RLS forgetting time constant", "s", 1e-3, 1e6)
    rls_reset_force: float = param(2.0, "RLS: the smoothed innovation must exceed this (and rls_change_sigmas of its "
                                   "noise) to count as a change", "N", 1e-3, 1e6)
    rls_change_time: float = param(1e-3, "RLS: time constant of the smoothed innovation (change detection)", "s",
                                   1e-5, 10.0)
    rls_change_sigmas: float = param(8.0, "RLS: change threshold in standard deviations of the smoothed "
                                     "innovation's noise", "", 1.0, 1e3)
    rls_refractory: float = param(0.05, "RLS: at most one change detection per this time", "s", 0.0, 1e3)
    rls_confidence: float = param(0.01, "RLS: K_m_hat is given out only while its std is below this fraction of "
                                  "it (else the last confident value is held)", "", 1e-6, 10.0)
    rls_stiffness_prior: float = param(1e4, "RLS: prior standard deviation of K_m after a reset", "N/m", 1.0, 1e12)
    rls_force_prior: float = param(1e4, "RLS: prior standard deviation of the force at x_ref after a reset", "N",
                                   1e-3, 1e12)
    rls_drift_limit: float = param(0.0003, "RLS: forgetting stops while the std of K_m_hat exceeds this fraction of it "
                                   "(bounded covariance)", "", 1e-6, 10.0)
    rls_noise_floor: float = param(0.1, "RLS: floor of the force noise sigma in its gain and confidence (the model "
                                   "error of an ideal bench)", "N", 1e-9, 1e3)


@dataclass(frozen=True)
class SpectrumParams:
    """Load spectrum F_r(t): one of the kinds in ``spectra.py``."""

    kind: str = param(
        "constant", "kind of load spectrum", "",
        choices=("constant", "steps", "ramp", "sine", "block", "csv", "procedure"),
    )
    level: float = param(1000.0, "constant level, ramp start, sine mean", "N", -1e7, 1e7)
    ramp_rate: float = param(0.0, "ramp slope", "N/s", -1e9, 1e9)
    ramp_end: float = param(math.inf, "ramp ends (then holds) at this time", "s", 0.0, math.inf)
    amplitude: float = param(0.0, "sine amplitude", "N", 0.0, 1e7)
    frequency: float = param(1.0, "sine frequency", "Hz", 0.0, 1e4)
    cycles: int = param(0, "sine cycle count, then hold the mean (0: unlimited)", "", 0, 2**31 - 1)
    step_times: tuple = param((0.0,), "step spectrum: times at which each level starts", "s")
    step_values: tuple = param((1000.0,), "step spectrum: the levels", "N")
    segment_kinds: tuple = param(("dwell",), "block program: ramp | dwell | sine per segment")
    segment_durations: tuple = param((1.0,), "block program: segment durations", "s")
    segment_levels: tuple = param((1000.0,), "block program: ramp end level / dwell level / sine mean", "N")
    segment_amplitudes: tuple = param((0.0,), "block program: sine amplitudes", "N")
    segment_frequencies: tuple = param((1.0,), "block program: sine frequencies", "Hz")
    segment_repeats: tuple = param((1,), "block program: repeat count per segment")
    program_repeats: int = param(1, "block program: repeats of the whole program", "", 1, 2**31 - 1)
    csv_path: str = param("", "CSV playback: file with two columns, time (s) and force (N)")
    procedure: str = param("", "test procedure: a procedure file (YAML, docs/procedures.md) for kind 'procedure'")
    start_time: float = param(
        0.0, "pre-test zero: the programme starts at this bench time; until then F_r = 0 and the actuator holds",
        "s", 0.0, 1e6)
