"""Linear model of the classical position loop, from the controller's own nominal model (issue 14).

Used to derive the classical law's position gain and to refuse settings that would limit-cycle, at
start and live. The plant is model (7) linearised in free space with the valve's spool lag:

    X / S = p_1 sqrt(P_s) / (s (s^2 + beta_2 s + beta_1))        S: spool position, V
    S / u = 1 / (1 + 2 zeta_v s / omega_v + s^2 / omega_v^2)      (1 for a static valve)
    P_L   = (m_p / A_p) (s^2 + beta_2 s) X                        (eq. 2: A_p P_L = m_p x'' + B_p x')

and the classical law (core.servo) breaks the loop at the valve input u:

    L(s) = [ (beta_1 / p_1) / sqrt(P_s) K_x (1 + w_i / s) + k_p s / (s + w_hp) (m_p / A_p)(s^2 + beta_2 s) ]
           x S/u x X/S x exp(-s T / 2)                            (zero-order hold: half a period)

The law divides its flow demand by sqrt(P_s - sign(u) P_L), so the loop gain does not depend on the
load; the pressure path is taken at P_L = 0 (its largest gain). The gain margin is the smallest over
the -180 deg crossings, the phase margin the smallest over the gain crossovers. The measured margins
(``hydraulic-loading freqresp``) check this model on the nonlinear bench.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .params import InnerParams

TARGET_GAIN_MARGIN_DB = 12.0  # the design target of the automatic gain
TARGET_PHASE_MARGIN_DEG = 55.0
MIN_GAIN_MARGIN_DB = 6.0  # below these a setting is refused: it would ring or limit-cycle
MIN_PHASE_MARGIN_DEG = 30.0


@dataclass(frozen=True)
class Margins:
    gain_margin_db: float  # inf: the phase never crosses -180 deg
    phase_margin_deg: float
    crossover_rad_s: float  # gain crossover (nan: none)
    phase_crossover_rad_s: float  # where the phase crosses -180 deg (nan: none)


def frequencies(period: float, n: int = 2000) -> np.ndarray:
    """A log grid from 0.1 rad/s to the Nyquist frequency pi / T."""
    return np.logspace(-1.0, math.log10(math.pi / period), n)


def valve_response(w: np.ndarray, natural_frequency: float, damping_ratio: float) -> np.ndarray:
    if math.isinf(natural_frequency):
        return np.ones_like(w, dtype=complex)
    r = w / (2.0 * math.pi * natural_frequency)
    return 1.0 / (1.0 - r * r + 2j * damping_ratio * r)


def loop_response(inner: InnerParams, period: float, w: np.ndarray, position_gain: float | None = None) -> np.ndarray:
    """L(jw) of the classical loop for these parameters (``position_gain`` overrides K_x)."""
    s = 1j * w
    kx = inner.position_gain if position_gain is None else position_gain
    ki = kx * inner.position_integral
    b1, b2, p1 = inner.nominal_beta_1, inner.nominal_beta_2, inner.input_gain
    root = math.sqrt(inner.supply_pressure)
    plant = p1 * root / (s * (s * s + b2 * s + b1))
    plant = plant * valve_response(w, inner.valve_natural_frequency, inner.valve_damping_ratio) * np.exp(-s * period / 2)
    position = (b1 / p1) / root * (kx + ki / s)
    pressure = inner.pressure_feedback * s / (s + inner.pressure_highpass) * (inner.piston_mass / inner.piston_area) * (
        s * s + b2 * s)
    return (position + pressure) * plant


def margins(w: np.ndarray, loop: np.ndarray) -> Margins:
    """Gain and phase margins of an open loop L(jw) sampled on the grid w (ascending)."""
    mag = np.abs(loop)
    phase = np.unwrap(np.angle(loop))
    gm, wpc = math.inf, math.nan
    # -180 deg (mod 360) crossings
    k = np.floor((phase + math.pi) / (2 * math.pi))
    for i in np.nonzero(np.diff(k))[0]:
        g = -20.0 * math.log10(max(mag[i], mag[i + 1]))
        if g < gm:
            gm, wpc = g, float(w[i])
    pm, wc = math.inf, math.nan
    for i in np.nonzero((mag[:-1] >= 1.0) & (mag[1:] < 1.0) | (mag[:-1] < 1.0) & (mag[1:] >= 1.0))[0]:
        p = math.degrees(phase[i]) % 360.0 - 180.0  # distance above -180 deg
        p = p if p <= 180.0 else p - 360.0
        if p < pm:
            pm, wc = p, float(w[i])
    return Margins(gm, pm, wc, wpc)


def classical_margins(inner: InnerParams, period: float, position_gain: float | None = None) -> Margins:
    w = frequencies(period)
    return margins(w, loop_response(inner, period, w, position_gain))


def automatic_position_gain(inner: InnerParams, period: float) -> float:
    """The largest K_x (1/s, a 1.5x grid from 10, then bisection to 1 %) whose modelled loop keeps TARGET margins
    (a coarse 300-point grid: cheap enough to run at every step of a parameter ramp)."""
    w = frequencies(period, 300)

    def ok(kx: float) -> bool:
        m = margins(w, loop_response(inner, period, w, kx))
        return m.gain_margin_db >= TARGET_GAIN_MARGIN_DB and m.phase_margin_deg >= TARGET_PHASE_MARGIN_DEG

    grid = [10.0 * 1.5**i for i in range(18)]  # 10 ... 9 850 1/s
    good = [i for i, kx in enumerate(grid) if ok(kx)]
    if not good:
        return grid[0]
    lo = grid[good[-1]]
    hi = lo * 1.5
    while hi / lo > 1.01:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo
