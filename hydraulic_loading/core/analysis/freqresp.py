"""Frequency-response estimation from a stepped-sine test (issue 14): pure numerics, no ROS.

At each test frequency f the excitation is a sine; after a settling time, an integer number of periods
of every signal is correlated with exp(-j 2 pi f t) (a single-bin DFT, which rejects the other
harmonics and averages the noise down as 1/sqrt(periods)). A transfer function is the ratio of two
such phasors. ``bandwidth`` is the first -3 dB crossing of a closed loop's magnitude, by interpolation
on log f; ``loop_margins`` reuses core.control.position.loop_model.margins on a measured open loop.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..control.position.loop_model import Margins, margins


def phasor(values: Sequence[float] | np.ndarray, times: Sequence[float] | np.ndarray, frequency: float) -> complex:
    """Complex amplitude P of the component Re(P e^(j 2 pi f t)) of ``values`` (whole periods expected)."""
    x = np.asarray(values, dtype=float)
    t = np.asarray(times, dtype=float)
    return complex(2.0 * np.mean((x - x.mean()) * np.exp(-2j * math.pi * frequency * t)))


def log_frequencies(low: float, high: float, count: int) -> list[float]:
    """``count`` log-spaced frequencies from ``low`` to ``high`` (Hz)."""
    return [float(f) for f in np.geomspace(low, high, count)]


def measurement_window(frequency: float, min_periods: int = 3, min_time: float = 0.1,
                       settle_periods: int = 2, min_settle: float = 0.05) -> tuple[float, float]:
    """(settling time, measuring time) for one frequency: whole periods, at least the given times."""
    period = 1.0 / frequency
    settle = max(settle_periods * period, min_settle)
    n = max(min_periods, math.ceil(min_time / period))
    return settle, n * period


def bandwidth(frequencies: Sequence[float], magnitude: Sequence[float]) -> float:
    """First frequency (Hz) where |T| falls below 1/sqrt(2) of its low-frequency value (nan: never)."""
    f = np.asarray(frequencies, dtype=float)
    m = np.asarray(magnitude, dtype=float) / float(magnitude[0])
    level = 1.0 / math.sqrt(2.0)
    for i in range(1, len(f)):
        if m[i] < level <= m[i - 1]:
            a = (m[i - 1] - level) / (m[i - 1] - m[i])
            return float(math.exp(math.log(f[i - 1]) + a * (math.log(f[i]) - math.log(f[i - 1]))))
    return math.nan


def loop_margins(frequencies: Sequence[float], loop: Sequence[complex]) -> Margins:
    """Gain / phase margins of a measured open loop (crossovers in rad/s), interpolated in log f."""
    f = np.asarray(frequencies, dtype=float)
    lg = np.log(f)
    fine = np.linspace(lg[0], lg[-1], 4000)
    values = np.asarray(loop, dtype=complex)
    mag = np.interp(fine, lg, np.log(np.abs(values)))
    ph = np.interp(fine, lg, np.unwrap(np.angle(values)))
    w = 2.0 * math.pi * np.exp(fine)
    return margins(w, np.exp(mag + 1j * ph))
