"""Sensor models of the bench: what the controllers measure of the true state (issue 10).

Each channel (LVDT, load cell, chamber pressures P_A and P_B) is, in signal order:

    first-order bandwidth (transducer + anti-alias filter), exact discretisation at the sample period:
        y_f[k] = y_f[k-1] + (1 - exp(-2 pi f_c dt)) (y[k] - y_f[k-1]),   started at the first true value
    + Gaussian noise, standard deviation sigma (white at the sample rate)
    + offset (bias, zero error)
    ADC: clip to [range_low, range_high], mid-tread rounding (zero is a level) to
         LSB = (range_high - range_low) / 2^bits

``bits = 0`` means no ADC, ``bandwidth = inf`` no filter. All noise comes from one seeded generator,
so a run is reproducible. The controllers see only these values; the ground truth stays clean.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, fields
from typing import Any

from .schema import param

CHANNELS = ("position", "force", "pressure")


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


class SensorChannel:
    """``measure(dt, true_value, rng)`` -> the sampled reading of one channel."""

    def __init__(self, noise_std: float, offset: float, bits: int, range_low: float, range_high: float,
                 bandwidth: float) -> None:
        self.noise_std, self.offset = noise_std, offset
        self.low, self.high = range_low, range_high
        self.lsb = (range_high - range_low) / 2**bits if bits > 0 else 0.0
        self.bandwidth = bandwidth
        self._state: float | None = None
        self._dt = math.nan
        self._alpha = 1.0

    def measure(self, dt: float, value: float, rng: random.Random) -> float:
        if math.isfinite(self.bandwidth):
            if self._state is None:
                self._state = value
            else:
                if dt != self._dt:
                    self._dt, self._alpha = dt, 1.0 - math.exp(-2.0 * math.pi * self.bandwidth * dt)
                self._state += self._alpha * (value - self._state)
            value = self._state
        if self.noise_std:
            value += rng.gauss(0.0, self.noise_std)
        value += self.offset
        if self.lsb:
            value = min(max(value, self.low), self.high)
            value = round(value / self.lsb) * self.lsb
        return value


class SensorBank:
    """The four channels of the rig, one seeded generator: ``measure(dt, x, F, P_A, P_B)``."""

    def __init__(self, params: SensorParams, seed: int) -> None:
        self.params = params
        self.rng = random.Random(seed)
        self.set_params(params)

    def set_params(self, params: SensorParams) -> None:
        """New sensor models at a step boundary; the generator and the filter states are kept."""
        states = [c._state for c in self.channels()] if hasattr(self, "force") else [None] * 4
        self.params, self.passthrough = params, params.ideal
        self.position = SensorChannel(**params.channel("position"))
        self.force = SensorChannel(**params.channel("force"))
        self.pressure_a = SensorChannel(**params.channel("pressure"))
        self.pressure_b = SensorChannel(**params.channel("pressure"))
        for state, c in zip(states, self.channels(), strict=True):
            c._state = state

    def channels(self) -> tuple[SensorChannel, ...]:
        return self.position, self.force, self.pressure_a, self.pressure_b

    def measure(self, dt: float, x: float, f: float, pa: float, pb: float) -> tuple[float, float, float, float]:
        if self.passthrough:
            return x, f, pa, pb
        r = self.rng
        return (self.position.measure(dt, x, r), self.force.measure(dt, f, r), self.pressure_a.measure(dt, pa, r),
                self.pressure_b.measure(dt, pb, r))
