"""Command shaping: the outer loop's raw position command -> (x_c, x_c', x_c'', x_c''') (E10).

The inner loop's Assumption 1 needs x_c in C^3, but steps of F_r and jumps of K_m_hat step the
outer loop's output. A 4th-order critically damped low-pass, H(s) = omega_f^4 / (s + omega_f)^4,
in controllable form yields x_c and its first three derivatives as states; a step of the input
makes x_c'''' jump, so x_c''' is continuous. It is discretised exactly (zero-order hold) so it is
stable and accurate at any control period; the step costs 20 multiply-adds.
"""

from __future__ import annotations

import math

import numpy as np


def _zoh(omega: float, dt: float) -> tuple[list[list[float]], list[float]]:
    """Exact ZOH discretisation (Phi, Gamma) of the 4th-order filter with bandwidth omega."""
    w = omega
    a = np.array(
        [[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [-(w**4), -4 * w**3, -6 * w**2, -4 * w]]
    )
    b = np.array([0.0, 0.0, 0.0, w**4])
    m = np.zeros((5, 5))
    m[:4, :4] = a * dt
    m[:4, 4] = b * dt
    # matrix exponential by scaling and squaring with a Taylor series (numpy only)
    norm = np.abs(m).sum(axis=1).max()
    s = max(0, math.ceil(math.log2(norm)) + 1) if norm > 0.5 else 0
    ms = m / 2**s
    e = np.eye(5)
    term = np.eye(5)
    for k in range(1, 20):
        term = term @ ms / k
        e = e + term
    for _ in range(s):
        e = e @ e
    return e[:4, :4].tolist(), e[:4, 4].tolist()


class CommandFilter:
    """``step(dt, raw)`` -> (x_c, x_c', x_c'', x_c''')."""

    def __init__(self, bandwidth: float, initial: float = 0.0) -> None:
        self.bandwidth = bandwidth
        self.state = [initial, 0.0, 0.0, 0.0]
        self._dt = -1.0
        self._phi: list[list[float]] = []
        self._gamma: list[float] = []

    def set_bandwidth(self, bandwidth: float) -> None:
        """New bandwidth; the state (x_c and derivatives) is kept, so there is no bump."""
        self.bandwidth = bandwidth
        self._dt = -1.0

    def step(self, dt: float, raw: float) -> tuple[float, float, float, float]:
        """Advance one period with the raw command held; returns the state after the period."""
        if dt != self._dt:
            self._phi, self._gamma = _zoh(self.bandwidth, dt)
            self._dt = dt
        s0, s1, s2, s3 = self.state
        ph, g = self._phi, self._gamma
        self.state = [
            ph[0][0] * s0 + ph[0][1] * s1 + ph[0][2] * s2 + ph[0][3] * s3 + g[0] * raw,
            ph[1][0] * s0 + ph[1][1] * s1 + ph[1][2] * s2 + ph[1][3] * s3 + g[1] * raw,
            ph[2][0] * s0 + ph[2][1] * s1 + ph[2][2] * s2 + ph[2][3] * s3 + g[2] * raw,
            ph[3][0] * s0 + ph[3][1] * s1 + ph[3][2] * s2 + ph[3][3] * s3 + g[3] * raw,
        ]
        return self.state[0], self.state[1], self.state[2], self.state[3]
