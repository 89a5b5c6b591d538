"""Cyclic compensation (adaptive feed-forward cancellation): it learns a periodic error, passes little noise."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hydraulic_loading.core.control.force.harmonic import HarmonicCompensator
from hydraulic_loading.core.control.spectra import BlockProgram, Constant, Segment, Sine

DT = 2e-4
W = 2.0 * math.pi  # 1 Hz


def _loop(comp: HarmonicCompensator, seconds: float, noise: float = 0.0, seed: int = 0, size: float = 1.0,
          modulation: float = 0.0, tell_noise: bool = False) -> np.ndarray:
    """A plant that falls short by a periodic force d(t) (1st and 3rd harmonic): F = F_r - d + F_c; with
    ``modulation`` m the fundamental's amplitude moves as 1 + m sin(2 pi 0.1 t) (a slow disturbance through a
    nonlinear valve); ``tell_noise``: the compensator is given sigma_F (as the outer loop gives its tare's)."""
    rng = np.random.default_rng(seed)
    n = int(seconds / DT)
    err = np.empty(n)
    fc = 0.0
    for k in range(n):
        t = k * DT
        d = size * (0.15 * (1.0 + modulation * math.sin(0.2 * math.pi * t)) * math.sin(W * t + 0.7)
                    + 0.03 * math.cos(3 * W * t))
        err[k] = d - fc  # the true error: what the correction has not yet cancelled
        measured = err[k] + noise * rng.standard_normal()
        fc = comp.step(DT, (W, W * t, 500.0), measured, True, 0.0, noise if tell_noise else 0.0)[0]
    return err


def test_the_periodic_error_converges_at_each_learned_harmonic():
    comp = HarmonicCompensator(3, 2.0)
    err = _loop(comp, 8.0)
    last = np.abs(err[-int(1.0 / DT):])
    assert last.max() < 0.01 * 0.18  # the last second: under 1 % of the error's peak
    early = np.abs(err[:int(1.0 / DT)]).max()
    assert early > 50 * last.max()  # it started from the whole error (0.13 N at t = 0)


def _with_integral(compensate: bool, w_i: float = 100.0, seconds: float = 6.0) -> np.ndarray:
    """The outer loop's integral on F_E beside it (I' = w_i F_E): from F_c to F_E the loop is -s / (s + w_i)."""
    comp = HarmonicCompensator(1, 5.0)
    integral = fc = 0.0
    err = np.empty(int(seconds / DT))
    for k in range(err.size):
        t = k * DT
        err[k] = 0.8 * math.sin(W * t + 0.5) - fc - integral
        integral += DT * w_i * err[k]
        fc = comp.step(DT, (W, W * t, 500.0), err[k], True, w_i if compensate else 0.0)[0]
    return err


def test_beside_a_fast_integral_it_converges_only_through_the_loop_s_inverse():
    """w_i = 100 rad/s at 1 Hz: the loop's phase is 86 deg; the plain update barely moves, the compensated one
    takes the error (what the integral leaves, 0.05 N of 0.8 N) to under 1 % of that in the last second."""
    last = int(1.0 / DT)
    plain, compensated = np.abs(_with_integral(False)[-last:]).max(), np.abs(_with_integral(True)[-last:]).max()
    start = np.abs(_with_integral(False, seconds=1.0)).max()
    assert compensated < 0.01 * 0.05 and plain > 0.3 * 0.05 and start > 0.04


def test_a_harmonic_not_learned_stays():
    comp = HarmonicCompensator(1, 2.0)  # the fundamental only: the 3rd harmonic (0.03 N) is left
    err = _loop(comp, 8.0)
    last = err[-int(1.0 / DT):]
    assert 0.025 < np.abs(last).max() < 0.035


@pytest.mark.slow
def test_noise_passes_as_sigma_sqrt_gamma_dt_over_2_per_coefficient():
    """White measured noise sigma, no periodic error, the loop closed: the correction wanders with std
    sigma sqrt(gamma dt / 2) per coefficient (two per harmonic); over 8 seeds, within 25 %."""
    sigma, gamma = 1.0, 2.0
    wander = [np.std(_loop(HarmonicCompensator(1, gamma), 12.0, sigma, seed, 0.0)[int(4.0 / DT):]) for seed in range(8)]
    assert float(np.mean(wander)) == pytest.approx(sigma * math.sqrt(gamma * DT / 2.0), rel=0.25)


def test_off_or_not_cyclic_gives_nothing_and_a_new_sine_starts_from_zero():
    comp = HarmonicCompensator(2, 2.0)
    assert comp.step(DT, None, 5.0, True) == (0.0, 0.0, 0.0, 0.0)
    for k in range(1000):
        comp.step(DT, (W, W * k * DT, 500.0), 1.0, True)
    assert comp.cos_coefficients[0] != 0.0
    comp.step(DT, (2 * W, 0.0, 500.0), 0.0, True)  # another frequency: the learned ones do not apply
    assert comp.cos_coefficients == [0.0, 0.0]
    off = HarmonicCompensator(2, 0.0)
    assert off.step(DT, (W, 0.3, 500.0), 1.0, True) == (0.0, 0.0, 0.0, 0.0)


def test_the_correction_s_derivatives_are_those_of_its_sum():
    comp = HarmonicCompensator(2, 0.0)
    comp._key = (W, 500.0)
    comp.cos_coefficients, comp.sin_coefficients = [0.1, -0.02], [0.05, 0.03]
    h = 1e-5
    f = [comp.step(DT, (W, W * t, 500.0), 0.0, False) for t in (0.3 - h, 0.3, 0.3 + h)]
    assert f[1][1] == pytest.approx((f[2][0] - f[0][0]) / (2 * h), rel=1e-5)
    assert f[1][2] == pytest.approx((f[2][1] - f[0][1]) / (2 * h), rel=1e-5)
    assert f[1][3] == pytest.approx((f[2][2] - f[0][2]) / (2 * h), rel=1e-5)


def test_spectra_say_when_they_are_a_sine():
    assert Constant(1000.0).cyclic(1.0) is None
    s = Sine(1000.0, 500.0, 2.0, cycle_limit=3)
    w, phase, amp = s.cyclic(0.1)
    assert w == 4 * math.pi and phase == pytest.approx(0.4 * math.pi) and amp == 500.0
    assert s.cyclic(1.6) is None  # after its 3 cycles it holds the mean
    block = BlockProgram([(Segment("dwell", 1.0, 1000.0), 1), (Segment("sine", 2.0, 1000.0, 300.0, 5.0), 1)])
    assert block.cyclic(0.5) is None
    w, phase, amp = block.cyclic(1.1)
    assert w == 10 * math.pi and phase == pytest.approx(math.pi) and amp == 300.0


@pytest.mark.slow
def test_the_learning_rate_falls_as_the_running_mean_s_to_its_tracking_gain():
    """gamma until 2 / tau is smaller, then 2 / tau, floored at gamma_t: converged, it passes the noise of gamma_t."""
    comp = HarmonicCompensator(1, 5.0, tracking_gain=1.0)
    assert comp.learning_rate() == 5.0
    rates = {}
    for k in range(int(4.0 / DT)):
        comp.step(DT, (W, W * k * DT, 500.0), 0.0, True)
        rates[round((k + 1) * DT, 6)] = comp.learning_rate()
    assert rates[0.2] == 5.0 and rates[1.0] == pytest.approx(2.0, rel=1e-3) and rates[4.0] == 1.0
    # noise only, the loop closed: the correction wanders as for a fixed gain of gamma_t once 2 / tau is below it
    tails = [np.std(_loop(HarmonicCompensator(1, 5.0, tracking_gain=1.0), 12.0, 1.0, seed, 0.0)[int(4.0 / DT):])
             for seed in range(8)]
    assert float(np.mean(tails)) == pytest.approx(math.sqrt(1.0 * DT / 2.0), rel=0.25)
    assert float(np.mean(tails)) < 0.6 * math.sqrt(5.0 * DT / 2.0)  # well below what gamma = 5 passes
    # a new sine restarts at gamma
    comp.step(DT, (2 * W, 0.0, 500.0), 0.0, True)
    assert comp.learning_rate() == 5.0


@pytest.mark.slow
def test_the_floor_stays_at_the_tracking_gain_on_noise_and_rises_while_the_periodic_error_moves():
    """The adapted floor (variable step size): a steady periodic error under 1 N of noise leaves the floor at gamma_t
    once learnt, so the correction passes gamma_t's noise; one whose amplitude moves at 0.1 Hz raises it towards
    gamma and is tracked better than at the fixed floor."""
    steady_floor, steady_tail, fixed_tail = [], [], []
    for seed in range(6):
        comp = HarmonicCompensator(1, 5.0, tracking_gain=0.5)
        err = _loop(comp, 16.0, 1.0, seed, 0.0, tell_noise=True)
        steady_floor.append(comp.floor)
        steady_tail.append(np.std(err[int(10.0 / DT):]))
        steady = HarmonicCompensator(1, 5.0, tracking_gain=0.5, adaptive_floor=False)
        fixed_tail.append(np.std(_loop(steady, 16.0, 1.0, seed, 0.0, tell_noise=True)[int(10.0 / DT):]))
    assert max(steady_floor) < 1.0 and float(np.median(steady_floor)) == 0.5
    assert float(np.mean(steady_tail)) < 1.3 * float(np.mean(fixed_tail))  # gamma_t's noise, not gamma's
    assert float(np.mean(steady_tail)) < 0.6 * math.sqrt(5.0 * DT / 2.0)
    moving, fixed, floors = [], [], []
    for seed in range(3):
        comp = HarmonicCompensator(1, 5.0, tracking_gain=0.5)
        moving.append(np.std(_loop(comp, 20.0, 1.0, seed, 1.0, 0.6, tell_noise=True)[int(5.0 / DT):]))
        floors.append(comp.floor)
        held = HarmonicCompensator(1, 5.0, tracking_gain=0.5, adaptive_floor=False)
        fixed.append(np.std(_loop(held, 20.0, 1.0, seed, 1.0, 0.6, tell_noise=True)[int(5.0 / DT):]))
        assert held.floor == 0.5
    assert min(floors) > 1.0 and max(floors) <= 5.0  # raised, never above gamma
    # at the fixed 0.5 1/s the phasor lags its 0.057 N/s drift by 0.084 N (first order at gamma / 2 = 0.25 1/s
    # against the 0.63 rad/s modulation: 0.09 N x 0.93), about 0.04 N of std; the raised floor takes most of that
    # lag, while passing more noise (measured: 0.039 against 0.049 N)
    assert float(np.mean(moving)) < 0.85 * float(np.mean(fixed))
