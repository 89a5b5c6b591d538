"""Parameter sets of the rig and its controllers: one frozen dataclass per part.

Each field carries its description, SI unit and valid range as dataclass metadata. That metadata is
the single source for scenario-YAML validation, ROS ``ParameterDescriptor`` s and the README tables.
Symbols and equation numbers refer to the seed paper (``shared/paper``); ERRATA items are cited as E<n>.
"""

from __future__ import annotations

import math
from dataclasses import MISSING, dataclass, field, fields, replace
from typing import Any

from .damping import DAMPING_LAWS
from .faults import FaultParams
from .safety import SafetyParams
from .schema import ParameterError, param
from .sensors import SensorParams
from .stability import (
    check_control_period,
    check_damping,
    check_force_integral,
    check_tracking_integral,
    check_valve,
)
from .valve import ValveParams

__all__ = ["FaultParams", "ParameterError", "SafetyParams", "SensorParams", "ValveParams", "param"]


@dataclass(frozen=True)
class PlantParams:
    """Bench physics, Table 1 plus what the paper leaves open (E18)."""

    piston_mass: float = param(10.0, "m_p, total moving mass (Table 1)", "kg", 0.1, 1e4)
    viscous_damping: float = param(2000.0, "B_p, piston viscous damping (Table 1)", "N s/m", 0.0, 1e6)
    piston_area: float = param(4.71e-4, "A_p, effective piston area (Table 1)", "m^2", 1e-6, 1.0)
    supply_pressure: float = param(10e6, "P_s, supply pressure (Table 1)", "Pa", 1e5, 1e8)
    return_pressure: float = param(0.0, "P_r, return (tank) pressure, gauge", "Pa", 0.0, 1e7)
    total_volume: float = param(1.88e-4, "V_t, total control volume (Table 1)", "m^3", 1e-7, 1.0)
    bulk_modulus: float = param(6.9e8, "beta_e, effective oil bulk modulus (Table 1)", "Pa", 1e7, 1e10)
    valve_flow_gain: float = param(
        2.3938e-8, "k_t, total servo-valve flow gain (Table 1)", "m^3/(s V sqrt(Pa))", 1e-12, 1e-4
    )
    leakage_coefficient: float = param(
        1.55e-12, "C_t, internal leakage coefficient (Table 1)", "m^3/(s Pa)", 0.0, 1e-8
    )
    sea_stiffness: float = param(3.0e4, "K_s, series-elastic-actuator spring stiffness (Table 1)", "N/m", 1.0, 1e9)
    specimen_stiffness: float = param(1.0e5, "K_1, specimen stiffness (section 4)", "N/m", 1.0, 1e10)
    contact_position: float = param(
        0.1, "x_e, piston position at which the SEA touches the specimen (eq. 27, E4)", "m", -1.0, 1.0
    )
    stiffness_step_time: float = param(
        math.inf, "time of a sudden specimen-stiffness change (inf: none, section 4.2)", "s", 0.0, math.inf
    )
    stiffness_step_value: float = param(1.5e5, "K_1 after the sudden change", "N/m", 1.0, 1e10)
    stiffness_degradation_start: float = param(
        math.inf, "start of a linear specimen-stiffness degradation (inf: none)", "s", 0.0, math.inf
    )
    stiffness_degradation_rate: float = param(
        0.0, "loss of K_1 per second once degradation started (K_1 floors at 1 % of its start)", "N/(m s)", 0.0, 1e9
    )
    valve_input_limit: float = param(10.0, "|u| limit of the servo-valve input voltage", "V", 0.1, 100.0)
    max_substep: float = param(1e-4, "longest RK4 sub-step of the plant integration (E18)", "s", 1e-7, 1e-4)
    disturbance_amplitude: float = param(
        3000.0, "amplitude of Delta_1 (eq. 40), injected as a flow error q(t) in eq. (3) (E3)", "m/s^3", 0.0, 1e7
    )
    disturbance_frequency: float = param(0.1, "frequency of Delta_1 (eq. 40: 0.2 pi rad/s)", "Hz", 0.0, 1e3)
    initial_position: float = param(0.0, "piston position at t = 0 (at rest, E18)", "m", -1.0, 1.0)
    seed: int = param(0, "seed of the bench's noise generator (sensors.*)", "", 0, 2**31 - 1)

    @property
    def combined_stiffness(self) -> float:
        """K_m = K_s K_1 / (K_s + K_1), eq. (1), for the initial specimen."""
        return series_stiffness(self.sea_stiffness, self.specimen_stiffness)

    def nominal_beta(self) -> tuple[float, float]:
        """(beta_1, beta_2) of model (7) from these values, beta_2 as corrected by E2."""
        g = 4.0 * self.bulk_modulus / (self.piston_mass * self.total_volume)
        beta1 = g * (self.piston_area**2 + self.viscous_damping * self.leakage_coefficient)
        beta2 = 4.0 * self.bulk_modulus * self.leakage_coefficient / self.total_volume
        return beta1, beta2 + self.viscous_damping / self.piston_mass

    def input_gain(self) -> float:
        """p_1 = 4 k_t A_p beta_e / (m_p V_t), eq. (7)."""
        return 4.0 * self.valve_flow_gain * self.piston_area * self.bulk_modulus / (
            self.piston_mass * self.total_volume
        )


def series_stiffness(k_a: float, k_b: float) -> float:
    """Two springs in series, eq. (1)."""
    return k_a * k_b / (k_a + k_b)


_NOMINAL = PlantParams()
_NOMINAL_BETA = _NOMINAL.nominal_beta()


@dataclass(frozen=True)
class ObserverParams:
    """RBF neural-network state observer, eqs. (13)-(17), E5-E6."""

    bandwidth: float = param(1000.0, "l_0, observer bandwidth (section 4); error poles at (s + l_0)^3", "rad/s", 1.0, 1e5)
    omega_1: float = param(3.0, "omega_1 of eq. (13)", "", 0.0, 100.0)
    omega_2: float = param(3.0, "omega_2 of eq. (13)", "", 0.0, 100.0)
    omega_3: float = param(1.0, "omega_3 of eq. (13)", "", 0.0, 100.0)
    input_gain: float = param(_NOMINAL.input_gain(), "p_1, nominal valve input gain of model (7)", "m/(s^3 V sqrt(Pa))", 1e-6, 1e6)
    supply_pressure: float = param(10e6, "P_s known to the observer (for U of the applied u)", "Pa", 1e5, 1e8)
    nominal_beta_1: float = param(_NOMINAL_BETA[0], "beta_1 of the nominal model the network corrects", "1/s^2", 0.0, 1e8)
    nominal_beta_2: float = param(_NOMINAL_BETA[1], "beta_2 of the nominal model the network corrects (E2)", "1/s", 0.0, 1e6)
    velocity_range: float = param(1.2, "RBF centres span +-this piston velocity", "m/s", 1e-3, 100.0)
    acceleration_range: float = param(200.0, "RBF centres span +-this piston acceleration", "m/s^2", 1e-3, 1e5)
    nodes_per_axis: int = param(3, "RBF centres per input axis (grid over velocity x acceleration)", "", 1, 15)
    learning_rate_scale: float = param(
        0.05, "eta_1 / l_0^4 (eq. 17); the integral loop is stable below ~0.9", "", 0.0, 0.8
    )
    leakage_rate: float = param(1000.0, "rho_1, sigma-modification of eq. (17)", "1/(m s)", 0.0, 1e9)


@dataclass(frozen=True)
class InnerParams:
    """Adaptive backstepping position controller, eqs. (18)-(25), E7-E10, gains of section 4."""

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
    input_gain: float = param(_NOMINAL.input_gain(), "p_1, nominal valve input gain of model (7)", "m/(s^3 V sqrt(Pa))", 1e-6, 1e6)
    supply_pressure: float = param(10e6, "P_s known to the controller", "Pa", 1e5, 1e8)
    valve_input_limit: float = param(10.0, "|u| limit of the valve command", "V", 0.1, 100.0)
    command_filter_bandwidth: float = param(
        750.0, "omega_f of the 4th-order critically damped command filter making x_c C^3 (E10)", "rad/s", 1.0, 1e5
    )
    law: str = param(
        "auto", "position law: backstepping (the paper's, eqs. 18-25); classical (ours, core.servo: P+I with model and "
        "spool-lag feed-forward and load-pressure feedback, for a lagging valve); auto: backstepping for a static "
        "valve model, classical otherwise", "", choices=("auto", "backstepping", "classical"))
    valve_natural_frequency: float = param(
        math.inf, "the controller's model of the servo valve: spool natural frequency (data sheet; inf: static)",
        "Hz", 1.0, math.inf)
    valve_damping_ratio: float = param(0.7, "the controller's model of the servo valve: spool damping ratio", "",
                                       0.05, 5.0)
    position_gain: float = param(
        0.0, "classical: K_x, position-loop gain (velocity demand per position error; 0: the largest with 12 dB / "
        "65 deg modelled margins, core.loop_model)", "1/s", 0.0, 1e4)
    feedforward_extra_lead: float = param(0.0, "classical: feed-forward lead beyond the zero-order hold's T/2 (which the "
                                          "law takes from control_period), e.g. the sensors' lag", "s", 0.0, 0.01)
    feedforward_adaptation: float = param(
        0.0, "classical: gamma_ff, feed-forward adaptation rate at T_s 0.2 ms, scaled by 0.2 ms / T_s above it (0: fixed)",
        "1/(m s)", 0.0, 5e4)
    position_integral: float = param(10.0, "classical: w_i, integral corner of the position loop: rejects the slow "
                                     "flow disturbance on the LVDT, which is far less noisy in force units than the "
                                     "load cell (0: none; the outer loop's force integral then does it)",
                                     "rad/s", 0.0, 1e3)
    integral_speed_limit: float = param(
        0.5, "classical: the position integral holds while the command moves faster than this (travel such as "
        "the approach, which the velocity feed-forward and theta_v carry; inf: never holds)", "m/s", 0.0, math.inf)
    integral_acceleration_limit: float = param(
        20.0, "classical: the position integral also holds while the command accelerates harder than this (braking "
        "at the end of a rise or a step, where the piston catches up its lag; inf: never holds)", "m/s^2", 0.0,
        math.inf)
    pressure_feedback: float = param(-1.0, "classical: k_p, high-passed load-pressure feedback (hydraulic damping; "
                                     "< 0: designed with position_gain from the loop model, core.loop_model)",
                                     "V/Pa", -1.0, 1e-4)
    pressure_highpass: float = param(150.0, "classical: w_hp, corner of the load-pressure feedback's high-pass",
                                     "rad/s", 0.01, 1e4)
    nominal_beta_1: float = param(_NOMINAL_BETA[0], "classical: beta_1 of the nominal model (7) it inverts",
                                  "1/s^2", 1.0, 1e8)
    nominal_beta_2: float = param(_NOMINAL_BETA[1], "classical: beta_2 of the nominal model (7) it inverts (E2)",
                                  "1/s", 0.0, 1e6)
    piston_area: float = param(4.71e-4, "classical: A_p of the nominal model (load pressure from acceleration)",
                               "m^2", 1e-6, 1.0)
    piston_mass: float = param(10.0, "classical: m_p of the nominal model", "kg", 0.1, 1e4)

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
    contact_sigmas: float = param(5.0, "contact: threshold in units of the measured load-cell noise sigma_F "
                                  "(core.contact; 0: the paper's fixed threshold)", "", 0.0, 1e3)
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
class OuterParams:
    """Position-based impedance loop, eqs. (28)-(31), (38)-(39)."""

    damping_mode: str = param(
        "scheduled", "damping law: fixed B_d or variable (eqs. 38-39) as the paper; scheduled (ours, see docs/results.md)", "",
        choices=tuple(DAMPING_LAWS),
    )
    initial_state: str = param(
        "measured", "impedance state at the first sample (and after a reset): measured: e(0) = x_p(0) - x_r(0), "
        "e'(0) = 0, so the command starts where the piston is (bumpless); reference: e(0) = 0, the command steps "
        "to x_r (the literal reading of eq. 28)", "", choices=("measured", "reference"),
    )
    tare_time: float = param(1.0, "load-cell tare: offset and sigma_F measured in free space until the first "
                             "contact, at most this long (0: no tare; the run must start out of contact)", "s", 0.0, 1e3)
    force_noise_floor: float = param(0.0, "sigma_F is never taken below this (a known load-cell noise)", "N", 0.0, 1e3)
    impedance_mass: float = param(50.0, "m_d, eq. (28)", "kg", 1e-3, 1e6)
    impedance_damping: float = param(5000.0, "B_d for the fixed law, eq. (28)", "N s/m", 0.0, 1e8)
    impedance_stiffness: float = param(1000.0, "K_d, eq. (28)", "N/m", 0.0, 1e8)
    damping_initial: float = param(1000.0, "B_i, eq. (38)", "N s/m", 0.0, 1e8)
    damping_range: float = param(2e5, "B_h, eq. (38)", "N s/m", 0.0, 1e9)
    damping_sigma: float = param(100.0, "sigma, eq. (38)", "N^2", 1e-6, 1e9)
    damping_rate_threshold: float = param(200.0, "D_max, eq. (39): switch on |dF_E/dt| (E14)", "N/s", 0.0, 1e9)
    damping_rate_sigmas: float = param(
        5.0, "variable law, documented fix: the switch of (39) needs |dF_E/dt| above this many standard deviations "
        "of the filtered derivative's noise too (0: the paper's law as published)", "", 0.0, 1e3)
    error_rate_time_constant: float = param(1e-3, "time constant of the filtered derivative of F_E", "s", 0.0, 1.0)
    scheduled_bandwidth: float = param(
        150.0, "scheduled: impedance bandwidth w_i; m_d = K_m_hat / w_i^2, B_d = 2 zeta K_m_hat / w_i", "rad/s",
        1.0, 1e4,
    )
    scheduled_damping_ratio: float = param(1.0, "scheduled: damping ratio zeta of the force-error dynamics", "", 0.05, 10.0)
    approach_speed: float = param(
        1.0, "scheduled: the position command moves no faster than this (valve top speed ~1.15 m/s)", "m/s", 1e-4, 10.0
    )
    loading_speed: float = param(
        math.inf, "scheduled: in contact the position command moves no faster than this either (a loaded valve has "
        "less pressure drop, so the same speed needs more voltage; inf: approach_speed alone)", "m/s", 1e-4,
        math.inf)
    approach_deceleration: float = param(
        40.0, "scheduled: the command brakes at most this hard where it nears its target", "m/s^2", 1e-3, 1e5
    )
    integral_bandwidth: float = param(
        100.0, "scheduled: bandwidth of the integral action on F_E (removes the position loop's steady error); "
        "noise-scheduled with noise_reference and never above the impedance bandwidth it corrects", "rad/s",
        0.0, 1e4,
    )
    noise_reference: float = param(
        0.27, "scheduled: above this measured load-cell noise sigma_F the impedance bandwidth falls as "
        "noise_reference / sigma_F and the integral bandwidth as its square (inf: never)", "N", 1e-6, math.inf)
    integral_band: float = param(2.0, "scheduled: the integral runs only while |F_E| is below this", "N", 0.0, 1e6)
    hold_time: float = param(
        0.5, "scheduled: a static hold begins once the reference has stayed unchanged and the force within the "
        "integral's band this long (a step, a moving reference, a force twice the band away, e.g. a stiffness "
        "change, or an unload ends it); the tracking integral runs only in a hold (inf: never)", "s", 0.0, math.inf)
    hold_bandwidth_scale: float = param(
        1.0, "scheduled: while the load programme is static (F_r unchanged, its derivatives zero; a reference "
        "streamed live: unchanged for hold_time) the impedance's and the force integral's bandwidths are this "
        "fraction of their noise-scheduled values, so they average the load cell's noise over longer while the "
        "model carries a step; a moving programme (a sine) keeps them (1: the same everywhere)", "", 1e-3, 1.0)
    tracking_integral_bandwidth: float = param(
        0.0, "scheduled: w_x, in a static hold, bandwidth of the integral of the piston's deviation from the force "
        "loop's position target (x_t - x_p, on the LVDT): it takes the position loop's own slow error (the flow "
        "disturbance) out of the force with the LVDT's noise instead of the load cell's (0: none)", "rad/s",
        0.0, 1e3)
    harmonic_gain: float = param(
        5.0, "scheduled: gamma, learning rate of the cyclic compensation of a sine programme (adaptive feed-forward "
        "cancellation of F_E at its harmonics, core.harmonic; 0: off)", "1/s", 0.0, 100.0)
    harmonic_tracking_gain: float = param(
        math.inf, "scheduled: gamma_t, the cyclic compensation's learning rate falls from gamma as the running mean's "
        "2 / (time adapted) down to a floor of this (averages the load-cell noise out once converged), which rises "
        "towards gamma while the periodic error moves more than the load cell's noise explains (inf: gamma "
        "throughout)",
        "1/s", 0.0, math.inf)
    harmonic_adaptive_floor: bool = param(
        True, "scheduled: raise the cyclic compensation's floor above harmonic_tracking_gain while its error moves "
        "(false: the floor stays at harmonic_tracking_gain)")
    force_sensor_bandwidth: float = param(
        math.inf, "scheduled: the controller's model of its load cell's -3 dB bandwidth (data sheet; first order; inf: "
        "none): the cyclic compensation compares F_1 with F_r through it, so it zeroes the error of the true force, "
        "not of its lagged reading", "Hz", 1.0, math.inf)
    harmonics: int = param(1, "scheduled: harmonics of the sine the cyclic compensation learns (1: the fundamental; "
                           "each more passes as much noise again)", "", 0, 10)
    reference_feedforward: bool = param(
        True, "scheduled: feed the load programme's derivatives forward (false: a reference streamed live)"
    )

    def scheduled_bandwidths(self, scale: float) -> tuple[float, float]:
        """The scheduled law's (impedance, force-integral) bandwidths in rad/s at noise scale ``scale``
        (min(1, noise_reference / sigma_F); 1 with a quiet load cell): the impedance falls as the scale, the
        integral as its square and never above the impedance it corrects."""
        w = self.scheduled_bandwidth * scale
        return w, min(self.integral_bandwidth * scale * scale, w)


@dataclass(frozen=True)
class SpectrumParams:
    """Load spectrum F_r(t): one of the kinds in ``spectra.py``."""

    kind: str = param(
        "constant", "kind of load spectrum", "",
        choices=("constant", "steps", "ramp", "sine", "block", "csv"),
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
    start_time: float = param(
        0.0, "pre-test zero: the programme starts at this bench time; until then F_r = 0 and the outer loop holds "
        "the actuator where it is while the tare averages the load cell (all of it, however short outer.tare_time; "
        "outer.tare_time 0 turns the tare off, this zero included; the headline time and sine_start count from "
        "here, the plant's own times from the bench's 0)", "s", 0.0, 1e6)


@dataclass(frozen=True)
class RunParams:
    """What a run is: its length, control period and damping law."""

    scenario: str = param("custom", "scenario name")
    duration: float = param(10.0, "simulated duration", "s", 1e-6, 1e6)
    control_period: float = param(2e-4, "T_s, control period (checked against the stability limit of the gains)", "s", 1e-5, 1e-2)
    headline_event: str = param(
        "approach", "which result is this case's table row", "",
        choices=("approach", "step", "stiffness_change", "sine"),
    )
    headline_time: float = param(0.0, "time of the headline event (programme time: from spectrum.start_time)", "s",
                                 0.0, 1e6)
    sine_start: float = param(5.0, "sine statistics are taken from this programme time on", "s", 0.0, 1e6)

    @property
    def steps(self) -> int:
        """Control periods in the run, round(duration / control_period)."""
        return int(round(self.duration / self.control_period))


PART_TYPES: dict[str, type] = {
    "plant": PlantParams,
    "sensors": SensorParams,
    "valve": ValveParams,
    "observer": ObserverParams,
    "inner": InnerParams,
    "estimator": EstimatorParams,
    "outer": OuterParams,
    "spectrum": SpectrumParams,
    "safety": SafetyParams,
    "fault": FaultParams,
}


@dataclass(frozen=True)
class RigConfig:
    """Every parameter of one run, grouped by part (keys in YAML: ``plant.specimen_stiffness`` ...)."""

    run: RunParams = field(default_factory=RunParams)
    plant: PlantParams = field(default_factory=PlantParams)
    sensors: SensorParams = field(default_factory=SensorParams)
    valve: ValveParams = field(default_factory=ValveParams)
    observer: ObserverParams = field(default_factory=ObserverParams)
    inner: InnerParams = field(default_factory=InnerParams)
    estimator: EstimatorParams = field(default_factory=EstimatorParams)
    outer: OuterParams = field(default_factory=OuterParams)
    spectrum: SpectrumParams = field(default_factory=SpectrumParams)
    safety: SafetyParams = field(default_factory=SafetyParams)
    fault: FaultParams = field(default_factory=FaultParams)

    def with_values(self, flat: dict[str, Any]) -> RigConfig:
        """A copy with flat dotted values applied (``{'outer.damping_mode': 'variable'}``), validated."""
        groups: dict[str, dict[str, Any]] = {}
        for key, value in flat.items():
            part, _, name = key.rpartition(".")
            part = part or "run"
            if part not in ("run", *PART_TYPES):
                raise ParameterError(key, f"unknown part '{part}'; known: run, {', '.join(PART_TYPES)}")
            groups.setdefault(part, {})[name] = value
        changes = {}
        for part, values in groups.items():
            current = getattr(self, part)
            changes[part] = coerce(current, values, prefix="" if part == "run" else part + ".")
        new = replace(self, **changes)
        new.check()
        return new

    def check(self) -> None:
        """Checks across parts: the control period against the stability limit of the gains, the position
        law against the servo valve's bandwidth, the impedance damping against a floor for the stiffness estimate,
        the force integral against the position command's bandwidth, the tracking integral against the position loop's."""
        check_control_period(self.run.control_period, self.observer, self.inner)
        # the law against the controller's valve model and, where it is slower, the bench's valve
        for frequency in sorted({self.inner.valve_natural_frequency, self.valve.natural_frequency}):
            check_valve(self.run.control_period, self.observer, self.inner, frequency)
        check_damping(self.outer, self.estimator.initial_stiffness)
        check_force_integral(self.outer, self.inner)
        check_tracking_integral(self.run.control_period, self.outer, self.inner)
        from .envelope import check_programme  # (imports spectra, which imports this module)

        check_programme(self)

    def flat(self) -> dict[str, Any]:
        """All values as flat dotted names (run parameters without prefix)."""
        out: dict[str, Any] = {}
        for part in ("run", *PART_TYPES):
            obj = getattr(self, part)
            prefix = "" if part == "run" else part + "."
            for f in fields(obj):
                out[prefix + f.name] = getattr(obj, f.name)
        return out


def _check_value(name: str, f: Any, value: Any) -> Any:
    """Type-coerce and range-check one field value; raise ParameterError with the reason."""
    meta = f.metadata
    default = f.default if f.default is not MISSING else f.default_factory()
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ParameterError(name, f"expected true/false, got {value!r}")
        return value
    if isinstance(default, tuple):
        if not isinstance(value, (list, tuple)):
            raise ParameterError(name, f"expected a list, got {value!r}")
        items = tuple(value)
        for item in items:
            if isinstance(item, float) and not math.isfinite(item):
                raise ParameterError(name, f"list holds a non-finite value {item!r}")
        return items
    if isinstance(default, str):
        if not isinstance(value, str):
            raise ParameterError(name, f"expected a string, got {value!r}")
        if meta.get("choices") and value not in meta["choices"]:
            raise ParameterError(name, f"'{value}' is not one of {', '.join(meta['choices'])}")
        return value
    if isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                value = int(value)
            else:
                raise ParameterError(name, f"expected an integer, got {value!r}")
    else:
        if isinstance(value, int) and not isinstance(value, bool):
            # as rclpy: an INTEGER is not a DOUBLE (declare_parameter raises InvalidParameterTypeException)
            raise ParameterError(name, f"expected a floating-point number, got the integer {value}; write {value}.0")
        if isinstance(value, bool) or not isinstance(value, float):
            raise ParameterError(name, f"expected a number, got {value!r}")
        if math.isnan(value):
            raise ParameterError(name, "is NaN")
    low, high = meta.get("low"), meta.get("high")
    if (low is not None and value < low) or (high is not None and value > high):
        unit = f" {meta['unit']}" if meta.get("unit") else ""
        raise ParameterError(name, f"{value} is outside [{low}, {high}]{unit}")
    if isinstance(value, float) and math.isinf(value) and not (high is not None and math.isinf(high)):
        raise ParameterError(name, "must be finite")
    return value


# parameters that were renamed: an old name is refused with the new one (params files, --set, -p)
RENAMED: dict[str, tuple[str, str]] = {
    "inner.feedforward_lead": ("inner.feedforward_extra_lead", "the zero-order hold's T/2 is now counted from "
                               "control_period; give only the lead beyond it (the old default 1e-4 s is 0.0 at 0.2 ms)"),
}


def renamed(name: str) -> ParameterError | None:
    """The error for a renamed parameter's old name, else None."""
    if name not in RENAMED:
        return None
    new, why = RENAMED[name]
    return ParameterError(name, f"renamed to {new}: {why}")


def coerce(obj: Any, values: dict[str, Any], prefix: str = "", check: bool = True) -> Any:
    """A copy of dataclass ``obj`` with ``values`` applied after type and range checks
    (and, with ``check``, the checks across its fields)."""
    by_name = {f.name: f for f in fields(obj)}
    clean = {}
    for name, value in values.items():
        if name not in by_name:
            err = renamed(prefix + name)
            if err is not None:
                raise err
            import difflib

            near = difflib.get_close_matches(name, list(by_name), n=3)
            hint = f" (did you mean {', '.join(prefix + n for n in near)}?)" if near else ""
            raise ParameterError(prefix + name, f"unknown parameter{hint}")
        clean[name] = _check_value(prefix + name, by_name[name], value)
    new = replace(obj, **clean)
    if check:
        cross_check(new, prefix)
    return new


NON_NEGATIVE_FAULTS = {"latency": "a delay in s", "noise_burst": "a noise std", "supply_loss": "a supply factor"}


def cross_check(obj: Any, prefix: str = "") -> None:
    """Checks that involve more than one field of a part."""
    if isinstance(obj, InnerParams):
        for i in (1, 2):
            lo, hi, init = (getattr(obj, f"beta_{i}_{s}") for s in ("min", "max", "initial"))
            if not lo <= init <= hi:
                raise ParameterError(
                    f"{prefix}beta_{i}_initial", f"{init} lies outside its bounds [{lo}, {hi}]; widen the bounds"
                )
    if isinstance(obj, EstimatorParams):
        if not obj.stiffness_min <= obj.initial_stiffness <= obj.stiffness_max:
            raise ParameterError(
                f"{prefix}initial_stiffness",
                f"{obj.initial_stiffness} lies outside [{obj.stiffness_min}, {obj.stiffness_max}]; widen the bounds",
            )
    if isinstance(obj, SpectrumParams):
        if obj.kind == "steps":
            if len(obj.step_times) != len(obj.step_values) or not obj.step_times:
                raise ParameterError(f"{prefix}step_values", "needs one value per entry of step_times")
            if any(b <= a for a, b in zip(obj.step_times, obj.step_times[1:], strict=False)):
                raise ParameterError(f"{prefix}step_times", "must increase strictly")
        if obj.kind == "block":
            n = len(obj.segment_kinds)
            for name in ("segment_durations", "segment_levels", "segment_amplitudes", "segment_frequencies", "segment_repeats"):
                if len(getattr(obj, name)) != n:
                    raise ParameterError(f"{prefix}{name}", f"needs {n} entries, one per segment_kinds entry")
            for kind in obj.segment_kinds:
                if kind not in ("ramp", "dwell", "sine"):
                    raise ParameterError(f"{prefix}segment_kinds", f"'{kind}' is not one of ramp, dwell, sine")
            if any(d <= 0 for d in obj.segment_durations):
                raise ParameterError(f"{prefix}segment_durations", "every duration must be positive")
        if obj.kind == "csv" and not obj.csv_path:
            raise ParameterError(f"{prefix}csv_path", "a csv spectrum needs csv_path")
    if isinstance(obj, FaultParams) and obj.kind in NON_NEGATIVE_FAULTS and not obj.magnitude >= 0.0:
        raise ParameterError(f"{prefix}magnitude", f"a {obj.kind} fault's magnitude ({NON_NEGATIVE_FAULTS[obj.kind]}) "
                             f"must be >= 0, got {obj.magnitude:g}")


def describe(obj_type: type) -> list[dict[str, Any]]:
    """Field name, default, description, unit and range of a parameter dataclass (for docs and ROS)."""
    rows = []
    for f in fields(obj_type):
        default = f.default if f.default is not MISSING else f.default_factory()  # type: ignore[operator]
        rows.append({"name": f.name, "default": default, **f.metadata})
    return rows



def choices_of(obj_type: type, name: str) -> tuple[str, ...]:
    """The allowed values of a string parameter (its metadata: one source for YAML, ROS, the CLI and docs)."""
    return tuple(next(f for f in fields(obj_type) if f.name == name).metadata["choices"])
