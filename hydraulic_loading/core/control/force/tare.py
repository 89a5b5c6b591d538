"""Load-cell tare (auto-zero) and noise measurement, in free space before the first contact.

Out of contact F_1 = 0 exactly (eq. 27), so everything the load cell reads then is its offset plus
its noise. From the first sample until contact is first detected (at most ``outer.tare.time``) the tare
keeps the running mean (the offset, subtracted from every later reading) and standard deviation
(sigma_F, the unit of every force threshold: contact detection, estimator gates, change detection,
the variable law's switch) of the raw readings (Welford's update). It assumes the run starts out of
contact; ``outer.tare.time: 0`` turns it off (then offset 0, sigma_F from ``outer.tare.noise_floor``).
A pre-test zero (``spectrum.start_time``: the rig holds still before the programme) adds all of its readings,
whatever ``outer.tare.time``: the offset's error falls as sigma_F / sqrt(n), and the ~0.13 s of free space the paper's
approach leaves hold it to ~0.04 N at sigma_F = 1 N (bench/tare_error.py).
"""

from __future__ import annotations

import math


class LoadCellTare:
    """``step(dt, force)`` while not frozen; ``offset`` and ``sigma`` at any time."""

    def __init__(self, tare_time: float, noise_floor: float) -> None:
        self.tare_time = tare_time
        self.noise_floor = noise_floor  # N, sigma_F is never taken below this
        self.n = 0
        self.offset = 0.0
        self._m2 = 0.0
        self._time = 0.0
        self.frozen = tare_time <= 0.0
        self.sigma = noise_floor  # the measured load-cell noise standard deviation (N), floored

    def _update_sigma(self) -> None:
        var = self._m2 / (self.n - 1) if self.n > 1 else 0.0
        self.sigma = max(math.sqrt(var), self.noise_floor)

    def step(self, dt: float, force: float, timed: bool = True) -> None:
        """Add one free-space reading (ignored once frozen); ``timed`` False: a pre-test zero's reading, which
        does not count against ``outer.tare.time``."""
        if self.frozen:
            return
        self.n += 1
        d = force - self.offset
        self.offset += d / self.n
        self._m2 += d * (force - self.offset)
        self._update_sigma()
        if not timed:
            return
        self._time += dt
        if self._time >= self.tare_time:
            self.frozen = True

    def freeze(self) -> None:
        """Contact: the readings are no longer offset and noise."""
        self.frozen = True
