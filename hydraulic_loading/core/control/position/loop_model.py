"""Linear model of the classical position loop, from the controller's own nominal model (issue 14).

Used to derive the classical law's position gain and to refuse settings that would limit-cycle, at
start and live. The plant is model (7) linearised in free space with the valve's spool lag:

    X / S = p_1 sqrt(P_s) / (s (s^2 + beta_2 s + beta_1))        S: spool position, V
    S / u = 1 / (1 + 2 zeta_v s / omega_v + s^2 / omega_v^2)      (1 for a static valve)
    P_L   = (m_p / A_p) (s^2 + beta_2 s) X                        (eq. 2: A_p P_L = m_p x'' + B_p x')

and the classical law (core.control.position.classical) breaks the loop at the valve input u:

    L(s) = [ (beta_1 / p_1) / sqrt(P_s) K_x (1 + w_i / s) + k_p s / (s + w_hp) (m_p / A_p)(s^2 + beta_2 s) ]
           x S/u x X/S x exp(-s T / 2)                            (zero-order hold: half a period)

The law divides its flow demand by sqrt(P_s - sign(u) P_L), so the loop gain does not depend on the
load; the pressure path is taken at P_L = 0 (its largest gain). The gain margin is the smallest over
the -180 deg crossings, the phase margin the smallest over the gain crossovers. The measured margins
(``hydraulic-loading freqresp``) check this model on the nonlinear bench.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ...params import NominalParams

if TYPE_CHECKING:
    from ...params import InnerParams

TARGET_GAIN_MARGIN_DB = 12.0  # the design target of the automatic gain
TARGET_PHASE_MARGIN_DEG = 65.0
# ... and on the plants it must stand (bulk modulus x, valve flow gain x), robust margins:
ROBUST_PLANTS = ((0.7, 1.0), (1.0, 1.25), (1.0, 0.8))
ROBUST_GAIN_MARGIN_DB = 12.0
ROBUST_PHASE_MARGIN_DEG = 50.0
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


def loop_response(inner: InnerParams, period: float, w: np.ndarray, position_gain: float | None = None,
                  pressure_feedback: float | None = None, bulk_scale: float = 1.0, flow_scale: float = 1.0, *,
                  nominal: NominalParams | None = None) -> np.ndarray:
    """L(jw) of the classical loop for these parameters (``position_gain``, ``pressure_feedback`` override) and the
    nominal model (model 7; default the code's); the plant's bulk modulus and valve flow gain may differ from that
    model by the given factors."""
    nm = nominal or NominalParams()
    s = 1j * w
    kx = inner.classical.position_gain if position_gain is None else position_gain
    ki = kx * inner.classical.position_integral
    b1, b2, p1 = nm.beta_1, nm.beta_2, nm.input_gain
    root = math.sqrt(nm.supply_pressure)
    plant = p1 * bulk_scale * flow_scale * root / (s * (s * s + b2 * s + b1 * bulk_scale))
    plant = plant * valve_response(w, inner.valve_natural_frequency, inner.valve_damping_ratio) * np.exp(-s * period / 2)
    position = (b1 / p1) / root * (kx + ki / s)
    kp = inner.classical.pressure_feedback if pressure_feedback is None else pressure_feedback
    pressure = max(kp, 0.0) * s / (s + inner.classical.pressure_highpass) * (nm.piston_mass / nm.piston_area) * (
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


def classical_margins(inner: InnerParams, period: float, position_gain: float | None = None,
                      pressure_feedback: float | None = None, *, nominal: NominalParams | None = None) -> Margins:
    w = frequencies(period)
    return margins(w, loop_response(inner, period, w, position_gain, pressure_feedback, nominal=nominal))


PRESSURE_FEEDBACK_GRID = (0.0, 5e-8, 1e-7, 1.5e-7, 2e-7, 2.5e-7)  # V/Pa, for the automatic design


def automatic_position_gain(inner: InnerParams, period: float, pressure_feedback: float | None = None, *,
                            nominal: NominalParams | None = None) -> float:
    """The largest K_x (1/s, a 1.5x grid from 10, then bisection to 1 %) whose modelled loop keeps TARGET
    margins with this pressure feedback, and ROBUST margins on the ROBUST_PLANTS (coarse 300-point grid)."""
    w = frequencies(period, 300)
    model = inner if pressure_feedback is None else replace(
        inner, classical=replace(inner.classical, pressure_feedback=pressure_feedback))

    def ok(kx: float) -> bool:
        m = margins(w, loop_response(model, period, w, kx, nominal=nominal))
        if m.gain_margin_db < TARGET_GAIN_MARGIN_DB or m.phase_margin_deg < TARGET_PHASE_MARGIN_DEG:
            return False
        for bulk, flow in ROBUST_PLANTS:
            m = margins(w, loop_response(model, period, w, kx, bulk_scale=bulk, flow_scale=flow, nominal=nominal))
            if m.gain_margin_db < ROBUST_GAIN_MARGIN_DB or m.phase_margin_deg < ROBUST_PHASE_MARGIN_DEG:
                return False
        return True

    grid = [10.0 * 1.5**i for i in range(18)]  # 10 ... 9 850 1/s
    good = [i for i, kx in enumerate(grid) if ok(kx)]
    if not good:
        return 0.0
    lo = grid[good[-1]]
    hi = lo * 1.5
    while hi / lo > 1.01:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


def automatic_design(inner: InnerParams, period: float, *, nominal: NominalParams | None = None) -> tuple[float, float]:
    """(K_x, k_p): ``inner.classical.position_gain`` and ``inner.classical.pressure_feedback`` where set (> 0), else the pair with the
    largest K_x that keeps TARGET modelled margins (k_p from PRESSURE_FEEDBACK_GRID; the largest k_p on a tie).
    Where no K_x keeps them, K_x falls back to 10 1/s (``automatic_design_status`` says so; the stability check
    refuses such a setting)."""
    kx, kp, _ = automatic_design_status(inner, period, nominal=nominal)
    return kx, kp


def automatic_design_status(inner: InnerParams, period: float, *,
                            nominal: NominalParams | None = None) -> tuple[float, float, bool]:
    """``automatic_design`` and whether it met its targets: False when no K_x keeps the TARGET and ROBUST margins
    (the 10 1/s fallback is not a design: e.g. a position integral too fast for the valve)."""
    if inner.classical.position_gain > 0.0 and inner.classical.pressure_feedback >= 0.0:
        return inner.classical.position_gain, inner.classical.pressure_feedback, True
    if inner.classical.pressure_feedback >= 0.0:
        kx = automatic_position_gain(inner, period, nominal=nominal)
        return max(10.0, kx), inner.classical.pressure_feedback, kx > 0.0
    if inner.classical.position_gain > 0.0:  # K_x given: the k_p with the largest modelled gain margin
        w = frequencies(period, 300)
        kps = PRESSURE_FEEDBACK_GRID
        gm = [margins(w, loop_response(inner, period, w, inner.classical.position_gain, kp, nominal=nominal)).gain_margin_db
              for kp in kps]
        return inner.classical.position_gain, kps[int(np.argmax(gm))], True
    best = (0.0, 0.0)
    for kp in PRESSURE_FEEDBACK_GRID:
        kx = automatic_position_gain(inner, period, kp, nominal=nominal)
        if kx >= best[0] * 0.98:
            best = (kx, kp)
    return max(10.0, best[0]), best[1], best[0] > 0.0
