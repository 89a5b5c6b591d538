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

from ..params import SensorParams

CHANNELS = ("position", "force", "pressure")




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
