"""Command shaping: the outer loop's raw position command r -> x_c and its first three derivatives (E10).

The inner loop's Assumption 1 needs x_c in C^3, but steps of F_r and jumps of K_m_hat step the
outer loop's output. A 4th-order critically damped tracking filter

    x_c^(4) = w^4 (r - x_c) + 4 w^3 (r1 - x_c^(1)) + 6 w^2 (r2 - x_c^(2)) + 4 w (r3 - x_c^(3))

keeps x_c and its derivatives as states; a step of r makes x_c^(4) jump, so x_c^(3) is continuous.
With no derivative feed-forward (r1 = r2 = r3 = 0, the paper's laws) it is the low-pass
w^4 / (s + w)^4. When the outer loop knows the derivatives r1..r3 of the smooth part of r (a load
programme known in advance), the tracking error x_c - r obeys (s + w)^4 e = -r^(4) only: the
filter's lag disappears (at 1 Hz it costs 4 x 2 pi / w = 0.084 rad at w = 300, ~40 N on the paper's
sine) while steps and estimate jumps are still shaped. Discretised exactly (zero-order hold), so it
is stable and accurate at any period.
"""

from __future__ import annotations

import numpy as np

from .discrete import expm


def _zoh(omega: float, dt: float) -> tuple[list[list[float]], list[list[float]]]:
    """Exact ZOH discretisation (Phi, Gamma) of the filter; Gamma's columns act on r, r1, r2, r3."""
    w = omega
    gains = [w**4, 4 * w**3, 6 * w**2, 4 * w]
    m = np.zeros((8, 8))
    m[0, 1] = m[1, 2] = m[2, 3] = dt
    m[3, :4] = [-g * dt for g in gains]
    m[3, 4:] = [g * dt for g in gains]
    e = expm(m)
    return e[:4, :4].tolist(), e[:4, 4:].tolist()


class CommandFilter:
    """``step(dt, r, r1, r2, r3)`` -> (x_c, x_c', x_c'', x_c''')."""

    def __init__(self, bandwidth: float, initial: float = 0.0) -> None:
        self.bandwidth = bandwidth
        self.state = [initial, 0.0, 0.0, 0.0]
        self._dt = -1.0
        self._phi: list[list[float]] = []
        self._gamma: list[list[float]] = []

    def set_bandwidth(self, bandwidth: float) -> None:
        """New bandwidth; the state (x_c and derivatives) is kept, so there is no bump."""
        self.bandwidth = bandwidth
        self._dt = -1.0

    def design(self, dt: float) -> None:
        """Discretise for period ``dt`` now (``step`` does it at its first call otherwise)."""
        if dt != self._dt:
            self._phi, self._gamma = _zoh(self.bandwidth, dt)
            self._dt = dt

    def step(
        self, dt: float, raw: float, d1: float = 0.0, d2: float = 0.0, d3: float = 0.0
    ) -> tuple[float, float, float, float]:
        """Advance one period with r and its fed-forward derivatives held; returns the state after it."""
        if dt != self._dt:
            self.design(dt)
        s0, s1, s2, s3 = self.state
        ph, g = self._phi, self._gamma
        if d1 or d2 or d3:
            u = [gi[0] * raw + gi[1] * d1 + gi[2] * d2 + gi[3] * d3 for gi in g]
        else:
            u = [gi[0] * raw for gi in g]
        self.state = [
            ph[0][0] * s0 + ph[0][1] * s1 + ph[0][2] * s2 + ph[0][3] * s3 + u[0],
            ph[1][0] * s0 + ph[1][1] * s1 + ph[1][2] * s2 + ph[1][3] * s3 + u[1],
            ph[2][0] * s0 + ph[2][1] * s1 + ph[2][2] * s2 + ph[2][3] * s3 + u[2],
            ph[3][0] * s0 + ph[3][1] * s1 + ph[3][2] * s2 + ph[3][3] * s3 + u[3],
        ]
        return self.state[0], self.state[1], self.state[2], self.state[3]
