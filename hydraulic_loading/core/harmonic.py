"""Cyclic (harmonic) compensation of a sinusoidal load programme: adaptive feed-forward cancellation (ours).

Fatigue controllers correct the amplitude and phase of a cyclic load from cycle to cycle (amplitude / phase
control). This is the continuous form (adaptive feed-forward cancellation, Bodson et al. 1994): for the
programme's harmonics h = 1..n it learns the Fourier coefficients of the force error at h omega,

    a_h' = gamma F_E cos(h phi),   b_h' = gamma F_E sin(h phi),     phi = omega t (the programme's phase)
    F_c  = sum_h a_h cos(h phi) + b_h sin(h phi)                     added to the force the command asks for

a resonant integrator at each harmonic: infinite loop gain at h omega, so the periodic error the loops leave
(the position loop's amplitude shortfall, the valve's square-root flow, K_m_hat's own error) goes to zero,
while noise passes only in a band of about gamma / 2 around each harmonic (each coefficient's noise is
sigma_F sqrt(gamma dt / 2)).

The outer loop's integral on F_E (bandwidth w_i) sees the correction too: from F_c to F_E the loop is
P(s) = -s / (s + w_i), whose phase at h omega (90 deg - atan(h omega / w_i)) nears the +-90 deg at which the
plain update stops converging (measured: with ideal sensors, w_i = 100 rad/s, the 1 Hz error's phasor turned
instead of shrinking). The update is therefore taken through the inverse of that model (phase and gain), so
the coefficients converge at gamma / 2 whatever w_i is; what the position loop adds at these frequencies is a
few degrees. The coefficients belong to one (omega, amplitude): a new sine starts from zero.

Learning rate: gamma at the start, then the running mean's 2 / tau (tau: the time it has adapted), floored at the
tracking gain gamma_t. Each coefficient's noise is sigma_F sqrt(gamma dt / 2), and a large gamma also narrows the
force loop's phase margin around the harmonic (R1 + 150 Hz valve, sine, 4 seeds: gamma 5 -> 1 takes the
1.5-5 Hz band of the true-force error from 0.032 to 0.025 N), so once the coefficients have converged a small
gain averages the noise out, and gamma_t keeps tracking slow changes (a specimen softening)."""

from __future__ import annotations

import math


class HarmonicCompensator:
    """``step(dt, cyclic, force_error, adapt)`` -> (F_c, F_c', F_c'', F_c''') in N, N/s, ..."""

    def __init__(self, harmonics: int, gain: float, tracking_gain: float = math.inf) -> None:
        self.harmonics = harmonics  # n
        self.gain = gain  # gamma, 1/s (0: off)
        self.tracking_gain = tracking_gain  # gamma_t, 1/s: the floor of the running-mean gain 2 / tau
        self.age = 0.0  # tau, s: how long these coefficients have adapted
        self.cos_coefficients = [0.0] * harmonics  # a_h, N
        self.sin_coefficients = [0.0] * harmonics  # b_h, N
        self._key: tuple[float, float] | None = None

    def set_params(self, harmonics: int, gain: float, tracking_gain: float = math.inf) -> None:
        """New gains (the learned coefficients and their age kept) or harmonic count (the removed harmonics'
        dropped)."""
        self.gain = gain
        self.tracking_gain = tracking_gain
        if harmonics != self.harmonics:
            keep = min(harmonics, self.harmonics)
            self.cos_coefficients = self.cos_coefficients[:keep] + [0.0] * (harmonics - keep)
            self.sin_coefficients = self.sin_coefficients[:keep] + [0.0] * (harmonics - keep)
            self.harmonics = harmonics

    def reset(self) -> None:
        self.cos_coefficients = [0.0] * self.harmonics
        self.sin_coefficients = [0.0] * self.harmonics
        self._key = None
        self.age = 0.0

    def learning_rate(self) -> float:
        """gamma now: min(gamma, max(gamma_t, 2 / tau)), 1/s."""
        if self.age <= 0.0:
            return self.gain
        return min(self.gain, max(self.tracking_gain, 2.0 / self.age))

    def step(self, dt: float, cyclic: tuple[float, float, float] | None, force_error: float,
             adapt: bool, integral_bandwidth: float = 0.0) -> tuple[float, float, float, float]:
        """One step: learn from F_E at the programme's phase (while ``adapt``), give out the correction;
        ``integral_bandwidth`` is w_i, the bandwidth of the integral on F_E that acts beside it (rad/s)."""
        if cyclic is None or self.harmonics == 0 or (self.gain == 0.0 and self._key is None):
            if self._key is not None:
                self.reset()
            return 0.0, 0.0, 0.0, 0.0
        omega, phase, amplitude = cyclic
        if self._key != (omega, amplitude):
            self.reset()
            self._key = (omega, amplitude)
        a, b = self.cos_coefficients, self.sin_coefficients
        g = 0.0
        if adapt:
            self.age += dt
            g = dt * self.learning_rate() * force_error
        f0 = f1 = f2 = f3 = 0.0
        for i in range(self.harmonics):
            h = i + 1
            c, s = math.cos(h * phase), math.sin(h * phase)
            w = h * omega
            if g:
                ea, eb = g * c, g * s
                if integral_bandwidth > 0.0:
                    # through the inverse of the loop, (s + w_i) / s = 1 - j w_i / (h omega) at s = j h omega
                    # (complex form: C = a - j b, E the error's phasor, C' = (gamma / 2) (1 - j q) E)
                    q = integral_bandwidth / w
                    ea, eb = ea - q * eb, eb + q * ea
                a[i] += ea
                b[i] += eb
            v = a[i] * c + b[i] * s
            d = w * (b[i] * c - a[i] * s)
            f0 += v
            f1 += d
            f2 -= w * w * v
            f3 -= w * w * d
        return f0, f1, f2, f3
