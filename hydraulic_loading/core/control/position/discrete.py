"""Sampled-data design helpers: the matrix exponential (zero-order hold) and observer pole placement by mapping
continuous poles s_i to z_i = exp(s_i T) (numpy only)."""

from __future__ import annotations

import math

import numpy as np


def expm(m: np.ndarray) -> np.ndarray:
    """exp(m) by scaling and squaring with a Taylor series (accurate to rounding for the rig's matrices)."""
    norm = float(np.abs(m).sum(axis=1).max())
    s = max(0, math.ceil(math.log2(norm)) + 1) if norm > 0.5 else 0
    ms = m / 2**s
    e = np.eye(m.shape[0])
    term = np.eye(m.shape[0])
    for k in range(1, 20):
        term = term @ ms / k
        e = e + term
    for _ in range(s):
        e = e @ e
    return e


def zoh(a: np.ndarray, b: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray]:
    """(Phi, Gamma) of x' = A x + B u with u held over ``period``: Phi = exp(A T), Gamma = int_0^T exp(A s) ds B."""
    n, m = a.shape[0], b.shape[1]
    big = np.zeros((n + m, n + m))
    big[:n, :n] = a * period
    big[:n, n:] = b * period
    e = expm(big)
    return e[:n, :n], e[:n, n:]


def observer_gain(phi: np.ndarray, c: np.ndarray, poles: np.ndarray) -> np.ndarray:
    """L with eig(Phi - L C) = ``poles`` (Ackermann's formula for a single output; the pair must be observable)."""
    n = phi.shape[0]
    obs = np.vstack([c @ np.linalg.matrix_power(phi, i) for i in range(n)])
    coeffs = np.real(np.poly(poles))  # z^n + a_1 z^(n-1) + ... (conjugate pairs: real)
    char = sum(coeffs[i] * np.linalg.matrix_power(phi, n - i) for i in range(n + 1))
    unit = np.zeros((n, 1))
    unit[-1, 0] = 1.0
    return np.asarray(char @ np.linalg.solve(obs, unit)).ravel()
