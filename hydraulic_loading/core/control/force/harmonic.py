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
gain averages the noise out, and gamma_t keeps tracking slow changes (a specimen softening).

The floor itself adapts to how fast the periodic error moves (a variable step size, as in VSS-LMS): at the end
of each cycle the error's mean phasor Z_k over that cycle is compared with the last cycle's. Noise alone leaves
consecutive residuals uncorrelated (E[Re Z_k conj Z_(k-1)] = 0, its spread v / sqrt 2 with v = 4 sigma_F^2 / N
the noise power of one cycle's phasor, N samples); a periodic error the coefficients lag behind (one the 0.1 Hz
disturbance modulates through a weak valve) leaves them alike. With rho = Re(Z_k conj Z_(k-1)) / v the floor
moves by exp(kappa (min(rho, 3) - 1)) per cycle between gamma_t and gamma (cycles with fewer than 90 % of their
samples learnt from are not compared), so it rises while a coherent residual is larger than one cycle's noise
(the first cycles, while the coefficients converge) and falls back to gamma_t, by 0.61 per cycle, once the
residual is noise. R1 + 1 s zero, sine, 4.4 max / mean / std over seeds (docs/results.md): 150 Hz valve, 40
seeds, 0.177 / 0.038 / 0.039 N at a fixed 2 1/s, 0.143 / 0.037 / 0.036 N at a fixed 0.5 1/s, 0.147 / 0.037 /
0.038 N adapted from 0.5; the 100 Hz valve with 20 % less flow gain, 40 seeds, 0.176 / 0.044 / 0.045 N at 2 1/s,
0.206 / 0.067 / 0.075 N at 0.5 1/s, 0.199 / 0.043 / 0.046 N adapted (median max 0.120, 0.168 and 0.128 N;
python bench/cyclic_floor.py --seeds 40)."""

from __future__ import annotations

import math

FLOOR_STEP = 0.5  # kappa: the floor's log-step per cycle per unit of rho's excess (rho's noise spread is 0.7)
FLOOR_RHO = 1.0  # rho at which the floor holds: a coherent residual as large as one cycle's noise
FLOOR_RHO_MAX = 3.0  # at most exp(kappa (3 - 1)) = 2.7 times up per cycle (down: exp(-kappa) = 0.61 on noise)


class HarmonicCompensator:
    """``step(dt, cyclic, force_error, adapt)`` -> (F_c, F_c', F_c'', F_c''') in N, N/s, ..."""

    def __init__(self, harmonics: int, gain: float, tracking_gain: float = math.inf, adaptive_floor: bool = True) -> None:
        self.harmonics = harmonics  # n
        self.gain = gain  # gamma, 1/s (0: off)
        self.tracking_gain = tracking_gain  # gamma_t, 1/s: the floor of the running-mean gain 2 / tau
        self.age = 0.0  # tau, s: how long these coefficients have adapted
        self.cos_coefficients = [0.0] * harmonics  # a_h, N
        self.sin_coefficients = [0.0] * harmonics  # b_h, N
        self._key: tuple[float, float] | None = None
        self.adaptive_floor = adaptive_floor  # False: the floor stays at gamma_t
        self.floor = tracking_gain  # the adapted floor of the learning rate, in [gamma_t, gamma], 1/s
        self._cycle: int | None = None  # index of the programme cycle being summed
        self._sums = [0j] * harmonics  # sum of F_E exp(-j h phi) over this cycle
        self._count = 0  # samples in _sums
        self._previous: list[complex] | None = None  # the last whole cycle's mean phasors Z_(k-1)

    def set_params(self, harmonics: int, gain: float, tracking_gain: float = math.inf,
                   adaptive_floor: bool = True) -> None:
        """New gains (the learned coefficients, their age and the floor kept, within the new bounds) or harmonic
        count (the removed harmonics' dropped)."""
        self.gain = gain
        self.tracking_gain = tracking_gain
        self.adaptive_floor = adaptive_floor
        self.floor = min(max(self.floor, tracking_gain), max(gain, tracking_gain)) if adaptive_floor else tracking_gain
        if harmonics != self.harmonics:
            keep = min(harmonics, self.harmonics)
            self.cos_coefficients = self.cos_coefficients[:keep] + [0.0] * (harmonics - keep)
            self.sin_coefficients = self.sin_coefficients[:keep] + [0.0] * (harmonics - keep)
            self.harmonics = harmonics
            self._restart_cycle()

    def reset(self) -> None:
        self.cos_coefficients = [0.0] * self.harmonics
        self.sin_coefficients = [0.0] * self.harmonics
        self._key = None
        self.age = 0.0
        self.floor = self.tracking_gain
        self._restart_cycle()

    def _restart_cycle(self) -> None:
        self._cycle, self._sums, self._count, self._previous = None, [0j] * self.harmonics, 0, None

    def learning_rate(self) -> float:
        """gamma now: min(gamma, max(floor, 2 / tau)), 1/s (floor: gamma_t, raised while the error moves)."""
        if self.age <= 0.0:
            return self.gain
        return min(self.gain, max(self.floor, 2.0 / self.age))

    def _close_cycle(self, omega: float, phase: float, dt: float, noise_std: float) -> None:
        """At a cycle's end compare its mean error phasors with the last cycle's and move the floor by
        exp(kappa (min(rho, 3) - 1)); step() sums the phasors."""
        cycle = math.floor(phase / (2.0 * math.pi))
        if cycle == self._cycle:
            return
        whole = self._count >= 0.9 * 2.0 * math.pi / (omega * dt)
        if whole and self._cycle is not None and cycle == self._cycle + 1:
            z = [2.0 * v / self._count for v in self._sums]
            if self._previous is not None and noise_std > 0.0:
                v = 4.0 * noise_std * noise_std / self._count  # E|Z|^2 of noise alone
                rho = sum((a * b.conjugate()).real for a, b in zip(z, self._previous, strict=True)) / (v * len(z))
                step = math.exp(FLOOR_STEP * (min(rho, FLOOR_RHO_MAX) - FLOOR_RHO))
                self.floor = min(max(self.floor * step, self.tracking_gain), self.gain)
            self._previous = z
        else:
            self._previous = None
        self._cycle, self._sums, self._count = cycle, [0j] * self.harmonics, 0

    def step(self, dt: float, cyclic: tuple[float, float, float] | None, force_error: float,
             adapt: bool, integral_bandwidth: float = 0.0, noise_std: float = 0.0) -> tuple[float, float, float, float]:
        """One step: learn from F_E at the programme's phase (while ``adapt``), give out the correction;
        ``integral_bandwidth`` is w_i, the bandwidth of the integral on F_E that acts beside it (rad/s);
        ``noise_std`` sigma_F, the load cell's measured noise (N; 0: the floor stays at gamma_t)."""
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
        summing = adapt and self.adaptive_floor and self.tracking_gain < self.gain
        if adapt:
            self.age += dt
            if summing:
                self._close_cycle(omega, phase, dt, noise_std)
                self._count += 1
            g = dt * self.learning_rate() * force_error
        f0 = f1 = f2 = f3 = 0.0
        for i in range(self.harmonics):
            h = i + 1
            c, s = math.cos(h * phase), math.sin(h * phase)
            w = h * omega
            if summing:
                self._sums[i] += force_error * complex(c, -s)  # this cycle's error phasor (the floor's)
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
