"""Contact detection in units of the measured load-cell noise, with persistence and hysteresis.

In contact when the tared force exceeds  on = max(contact_force_threshold, contact_sigmas sigma_F)
for ``persistence`` consecutive samples; out of contact again when it stays below on / 2 for as many.
The paper's gate "F_1 > 1 N" (E12) is the special case sigma_F = 0, persistence 1. With Gaussian noise
the chance that ``persistence`` free-space samples in a row all exceed k sigma is Q(k)^n: 2.9e-7^3
at the defaults (5 sigma, 3 samples), i.e. no false contact in 1e13 samples.
"""

from __future__ import annotations


class ContactDetector:
    """``step(force, sigma)`` -> in contact (bool)."""

    def __init__(self, threshold: float, sigmas: float, persistence: int) -> None:
        self.threshold, self.sigmas, self.persistence = threshold, sigmas, persistence
        self.in_contact = False
        self._count = 0

    def on_level(self, sigma: float) -> float:
        return max(self.threshold, self.sigmas * sigma)

    def step(self, force: float, sigma: float) -> bool:
        on = self.on_level(sigma)
        crossing = force < 0.5 * on if self.in_contact else force > on
        self._count = self._count + 1 if crossing else 0
        if self._count >= self.persistence:
            self.in_contact = not self.in_contact
            self._count = 0
        return self.in_contact
