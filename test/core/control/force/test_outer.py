"""Outer loop (core.control.force.controller): the bumpless start, the literal start, the fixed law's steady state."""

import pytest

from hydraulic_loading.core.control.force.phases import Phase

DT = 2e-4


def _controller(**outer):
    """An outer loop with ``outer`` parameters given by their names in the part (``hold__time`` for hold.time)."""
    from hydraulic_loading.core.control.force.controller import ImpedanceController
    from hydraulic_loading.core.control.spectra import build_spectrum
    from hydraulic_loading.core.params import EstimatorParams, OuterParams, SpectrumParams, coerce

    values = {k.replace("__", "."): v for k, v in outer.items()}
    return ImpedanceController(coerce(OuterParams(), values), EstimatorParams(), build_spectrum(SpectrumParams()))


@pytest.mark.parametrize("law", ["fixed", "variable", "scheduled"])
def test_the_command_starts_where_the_piston_is(law):
    """initial_state measured (the default): the first position command is the measured position (bumpless) for
    every law: at most one period of the approach speed away (the scheduled law's profile starts moving)."""
    out = _controller(damping_mode=law).step(DT, 0.0, 0.0123, 0.0)
    assert abs(out.position_command - 0.0123) <= 1.0 * DT + 1e-12


def test_the_literal_reading_steps_the_command_to_the_reference():
    """initial_state reference (eq. 28 read literally: e(0) = 0): the command jumps to x_r = F_r / K_m_hat + x_e_hat."""
    out = _controller(damping_mode="fixed", initial_state="reference").step(DT, 0.0, 0.0, 0.0)
    assert out.position_command == pytest.approx(1000.0 / 2.0e4 + 0.095, rel=1e-3)


def test_fixed_law_settles_on_a_spring_with_the_impedance_error():
    """On the estimator's own spring (K_m = K_m_hat(0), x_e = x_e_hat(0)) and a perfect position loop, the
    fixed law's force settles at F_r K_m / (K_m + K_d) ... plus its model-error term: within 1 % of F_r."""
    c = _controller(damping_mode="fixed")
    x, k_m, x_e = 0.0, 2.0e4, 0.095
    for k in range(40000):
        f = k_m * (x - x_e) if x > x_e else 0.0
        x = c.step(DT, k * DT, x, f).position_command  # the position loop follows the command exactly
    assert k_m * (x - x_e) == pytest.approx(1000.0, rel=0.01)


@pytest.mark.slow
def test_loading_speed_limits_the_command_in_contact_only():
    """Scheduled law, 4.3's first step (500 -> 1000 N at 2.5 s, 21.7 mm of command): with ``loading_speed``
    0.4 m/s below ``approach_speed`` 0.8 m/s the approach still reaches 0.8 m/s and the step's command
    moves no faster than 0.4 m/s (the profile's bound; the command filter only rounds it)."""
    import numpy as np

    from hydraulic_loading.runs.offline import simulate
    from hydraulic_loading.scenarios import load_scenario

    config, _ = load_scenario("step_spectrum", {"duration": 2.7, "outer.scheduled.approach_speed": 0.8,
                                                "outer.scheduled.loading_speed": 0.4})
    s = simulate(config).series
    speed = np.abs(np.diff(s["raw_position_command"])) / config.run.control_period
    contact = s["in_contact"][1:] > 0.5
    assert speed[~contact].max() == pytest.approx(0.8, rel=0.02)
    assert speed[contact].max() <= 0.4 * 1.001
    step = contact & (s["time"][1:] > 2.5)
    assert speed[step].max() >= 0.4 * 0.98  # the step is loading-speed limited, not slower


@pytest.mark.parametrize("law", ["fixed", "scheduled"])
def test_a_pre_test_zero_holds_the_actuator_and_then_starts_bumplessly(law):
    """spectrum.start_time 0.5 s: until then F_r = 0, the command stays where the piston was at the first sample
    and the tare averages every reading (2 500, more than outer.tare.time's 0.1 s allows); at the start the
    command begins at the piston (within one period of the approach speed)."""
    import random

    from hydraulic_loading.core.control.force.controller import ImpedanceController
    from hydraulic_loading.core.control.spectra import build_spectrum
    from hydraulic_loading.core.params import EstimatorParams, OuterParams, SpectrumParams, TareParams

    rng = random.Random(0)
    c = ImpedanceController(OuterParams(damping_mode=law, tare=TareParams(time=0.1)), EstimatorParams(),
                            build_spectrum(SpectrumParams(start_time=0.5)))
    for k in range(2500):
        out = c.step(DT, k * DT, 0.0123 + 1e-6 * rng.gauss(0.0, 1.0), 7.0 + rng.gauss(0.0, 1.0))
        assert out.position_command == out.reference_position and out.force_reference == 0.0
    assert out.position_command == pytest.approx(0.0123, abs=5e-6)
    assert c.tare.n == 2500 and not c.tare.frozen and c.tare.offset == pytest.approx(7.0, abs=5.0 / 50.0)
    out = c.step(DT, 0.5, 0.0123, 7.0)
    assert out.force_reference == 1000.0 and abs(out.position_command - 0.0123) <= 1.0 * DT + 1e-5


def test_no_contact_is_judged_before_the_tare_knows_the_noise():
    """A quantised load cell (LSB 0.153 N) whose first readings are equal gives sigma_F 0 from them, so the contact
    level would be the 1 N floor on 1 N of noise: three readings above it froze the tare for the whole run (R1,
    4 of 200 seeds). Until the tare has TARE_MIN_SAMPLES readings no contact is declared, and after them its
    sigma_F is the noise's."""
    import random

    from hydraulic_loading.core.control.force.controller import TARE_MIN_SAMPLES

    lsb = 10000.0 / 2**16
    rng = random.Random(5)
    c = _controller(damping_mode="scheduled", tare__time=0.1)
    readings = [-0.305, -0.305, -0.305, 1.3, 1.6, 1.2, 1.4]  # equal, then a run above 1 N: noise, not contact
    readings += [round(rng.gauss(0.0, 1.0) / lsb) * lsb for _ in range(400)]
    contact_at = [i for i, f in enumerate(readings) if c.step(DT, i * DT, 0.0, f).in_contact]
    assert not contact_at  # free space throughout (5 sigma, 3 samples in a row)
    assert c.tare.n >= TARE_MIN_SAMPLES and not c.tare.frozen
    assert c.tare.sigma == pytest.approx(1.0, rel=0.2)


def _hold_run(duration: float, deficit, **outer):
    """The scheduled law on the estimator's own spring (K_m 2e4 N/m, x_e 0.095 m: the RLS's initial guess, so the
    model is right) through a position loop that follows the command exactly but for ``deficit(t)`` (m): the
    piston sits that far short of it, as a flow disturbance leaves a real loop. Returns (times, F_r - F, controller)."""
    import math

    c = _controller(damping_mode="scheduled", **outer)
    x, k_m, x_e = 0.0, 2.0e4, 0.095
    times, errors = [], []
    for k in range(int(round(duration / DT))):
        t = k * DT
        f = k_m * (x - x_e) if x > x_e else 0.0
        out = c.step(DT, t, x, f)
        x = out.position_command - deficit(t)
        times.append(t)
        errors.append(out.force_reference - f)
        assert math.isfinite(x)
    return times, errors, c


@pytest.mark.slow
def test_the_tracking_integral_takes_a_slow_position_deficit_out_of_the_force():
    """A 20 um deficit at 0.1 Hz (the flow disturbance of eq. 40 is this slow) is 0.4 N of force on 2e4 N/m. In a
    static hold with the load-cell loops as slow as R1's (hold_bandwidth_scale 0.01: impedance 1.5, force integral
    1 rad/s; R1 runs 0.3 and 0.2 in a hold) the force integral alone leaves about half of it; the tracking
    integral at w_x 20 rad/s, on the LVDT, follows the deficit as a first-order lag: about 0.4 N x 0.63 / 20 =
    0.013 N left (we allow 0.03 N; measured 0.21 N without it, 0.012 N with it)."""
    import math

    def deficit(t):
        return 20e-6 * math.sin(2.0 * math.pi * 0.1 * t)

    def worst(**outer):
        times, errors, c = _hold_run(14.0, deficit, hold__bandwidth_scale=0.01, **outer)
        assert c.phases.state.settle_time > 10.0  # one static hold from the first second on
        return max(abs(e) for t, e in zip(times, errors, strict=True) if t > 4.0)

    without, with_tracking = worst(), worst(hold__tracking_bandwidth=20.0)
    assert without > 0.1
    assert with_tracking < 0.03


def test_the_hold_waits_for_a_still_force_and_the_tracking_integral_for_the_hold():
    """The hold begins only hold_time after the force has entered the band around a reference that does not
    move; the tracking integral does not integrate before it (the piston catching up at the end of the rise is
    not a deficit), and the hold ends when the force leaves twice the band (here a 5 um step of the deficit:
    0.1 N against a band of 2 N would not, 0.5 mm: 10 N, does)."""

    def deficit(t):
        return 5e-4 if t >= 2.0 else 1e-6

    times, errors, c = _hold_run(1.9, deficit, hold__tracking_bandwidth=20.0)
    entered = next(t for t, e in zip(times, errors, strict=True) if abs(e) < 2.0)
    # one hold since the force entered the band
    assert c.phases.state.settle_time == pytest.approx(1.9 - DT - entered, abs=2 * DT)
    assert c.phase == Phase.STATIC_HOLD
    _, _, c_early = _hold_run(entered + 0.4, deficit, hold__tracking_bandwidth=20.0)
    assert c_early.law.tracking == 0.0 and c_early.phase == Phase.CONTACT  # 0.4 s in the band: no hold yet (0.5 s)
    assert c.law.tracking == pytest.approx(1e-6, rel=0.05)  # the hold's tracking integral took the 1 um deficit
    _, _, c_after = _hold_run(2.05, deficit, hold__tracking_bandwidth=20.0)
    assert c_after.phases.state.settle_time < 0.05  # the 10 N excursion ended the hold
