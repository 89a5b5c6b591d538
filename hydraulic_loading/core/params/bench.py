"""Parameters of the bench: plant physics (Table 1), sensors, servo valve, injected faults."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

from ..schema import param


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


@dataclass(frozen=True)
class SensorParams:
    """Per-channel sensor models (ROS parameters ``sensors.*``); the defaults are ideal sensors."""

    position_noise_std: float = param(0.0, "LVDT noise standard deviation", "m", 0.0, 1e-2)
    position_offset: float = param(0.0, "LVDT offset (zero error)", "m", -0.1, 0.1)
    position_bits: int = param(0, "LVDT ADC resolution (0: no quantization)", "", 0, 32)
    position_range_low: float = param(-0.05, "LVDT ADC range, low end", "m", -1.0, 1.0)
    position_range_high: float = param(0.25, "LVDT ADC range, high end", "m", -1.0, 1.0)
    position_bandwidth: float = param(math.inf, "LVDT -3 dB bandwidth (first order; inf: none)", "Hz", 1.0, math.inf)
    force_noise_std: float = param(0.0, "load-cell noise standard deviation", "N", 0.0, 1e3)
    force_offset: float = param(0.0, "load-cell offset (zero error, removed by the tare)", "N", -1e4, 1e4)
    force_bits: int = param(0, "load-cell ADC resolution (0: no quantization)", "", 0, 32)
    force_range_low: float = param(-5000.0, "load-cell ADC range, low end", "N", -1e7, 1e7)
    force_range_high: float = param(5000.0, "load-cell ADC range, high end", "N", -1e7, 1e7)
    force_bandwidth: float = param(math.inf, "load-cell -3 dB bandwidth (first order; inf: none)", "Hz", 1.0, math.inf)
    pressure_noise_std: float = param(0.0, "chamber-pressure noise standard deviation (each of P_A, P_B)", "Pa",
                                      0.0, 1e6)
    pressure_offset: float = param(0.0, "chamber-pressure offset", "Pa", -1e6, 1e6)
    pressure_bits: int = param(0, "chamber-pressure ADC resolution (0: no quantization)", "", 0, 32)
    pressure_range_low: float = param(0.0, "chamber-pressure ADC range, low end", "Pa", -1e6, 1e8)
    pressure_range_high: float = param(21e6, "chamber-pressure ADC range, high end", "Pa", -1e6, 1e8)
    pressure_bandwidth: float = param(math.inf, "chamber-pressure -3 dB bandwidth (first order; inf: none)", "Hz",
                                      1.0, math.inf)

    def channel(self, name: str) -> dict[str, Any]:
        """The six values of one channel, without its prefix."""
        n = len(name) + 1
        return {f.name[n:]: getattr(self, f.name) for f in fields(self) if f.name.startswith(name + "_")}

    @property
    def ideal(self) -> bool:
        return self == SensorParams()


@dataclass(frozen=True)
class ValveParams:
    """Bench servo valve (ROS parameters ``valve.*``); the defaults are the paper's static valve."""

    natural_frequency: float = param(
        math.inf, "omega_v / 2 pi, natural frequency of the spool's second-order lag (inf: static valve, the "
        "paper's)", "Hz", 1.0, math.inf)
    damping_ratio: float = param(0.7, "zeta_v, damping ratio of the spool's lag", "", 0.05, 5.0)
    null_bias: float = param(0.0, "u_0, spool offset at zero command, in command volts", "V", -5.0, 5.0)

    @property
    def static(self) -> bool:
        return math.isinf(self.natural_frequency)

    @property
    def omega(self) -> float:
        """omega_v, rad/s."""
        return 2.0 * math.pi * self.natural_frequency

    def response(self, frequency: float) -> complex:
        """s/u at ``frequency`` (Hz): the spool's frequency response (1 for the static valve)."""
        if self.static:
            return 1.0 + 0.0j
        r = frequency / self.natural_frequency
        return 1.0 / complex(1.0 - r * r, 2.0 * self.damping_ratio * r)


SENSOR_FAULTS = ("dropout", "stuck", "spike", "noise_burst", "nan_value", "latency")


PLANT_FAULTS = ("supply_loss", "fracture", "degradation")


@dataclass(frozen=True)
class FaultParams:
    kind: str = param("none", "fault to inject", choices=("none", *SENSOR_FAULTS, *PLANT_FAULTS))
    signal: str = param("force", "sensor a sensor fault hits", choices=("position", "force", "pressure_a", "pressure_b", "all"))
    start: float = param(1.0, "when the fault begins", "s", 0.0, 1e6)
    duration: float = param(math.inf, "how long it lasts (inf: to the end)", "s", 0.0, math.inf)
    magnitude: float = param(0.0, "spike size (SI unit of the signal), noise std, latency (s), supply factor, "
                             "degradation rate (N/(m s))", "", -1e9, 1e9)
    seed: int = param(0, "seed of the noise-burst generator", "", 0, 2**31 - 1)
