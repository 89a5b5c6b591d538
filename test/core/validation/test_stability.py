"""Stability guards (core.validation.stability): the fits against the measured rows they came from, and the refusals."""

import math

import pytest

from hydraulic_loading.core.params import (
    HoldParams,
    ImpedanceParams,
    InnerParams,
    ObserverParams,
    OuterParams,
    ScheduledParams,
    replace_leaves,
)
from hydraulic_loading.core.schema import ParameterError
from hydraulic_loading.core.validation.stability import (
    check_control_period,
    check_damping,
    check_valve,
    control_period_limit,
    valve_frequency_limit,
)

# (l0, k1 = k2, k3) -> measured period limit of backstepping with the sampled-data observer, ms (bisection,
# bench/period_limit.py, the docstring's table)
PERIOD_ROWS = [(1000, 1000, 1500, 0.737), (500, 1000, 1500, 0.573), (2000, 1000, 1500, 0.552),
               (4000, 1000, 1500, 0.422), (250, 1000, 1500, 0.562), (1000, 1000, 3000, 0.407),
               (1000, 1000, 750, 0.914), (1000, 500, 750, 1.24), (500, 500, 750, 1.22), (250, 250, 375, 1.98),
               (1000, 2000, 3000, 0.289)]
# (l0, k1 = k2, k3) -> measured valve frequency band below which backstepping limit-cycles, Hz
VALVE_ROWS = [(1000, 1000, 1500, 219, 225), (500, 1000, 1500, 148, 152), (1500, 1000, 1500, 252, 259),
              (1000, 1000, 3000, 245, 252)]


@pytest.mark.parametrize("l0, k, k3, limit_ms", PERIOD_ROWS)
def test_period_fit_is_conservative_on_every_measured_row(l0, k, k3, limit_ms):
    """The guard (90 % of the fit) never accepts a period the bisection saw limit-cycling, nor refuses one under
    60 % of the measured limit."""
    inner = InnerParams(k_1=float(k), k_2=float(k), k_3=float(k3), law="backstepping")
    fit = control_period_limit(ObserverParams(bandwidth=float(l0)), inner)
    assert 0.6 * limit_ms <= 0.9 * fit * 1e3 <= limit_ms


def test_the_classical_law_has_no_fitted_period_limit():
    """It designs its gain for the period (core.control.position.loop_model) and is checked on its margins there."""
    assert control_period_limit(ObserverParams(), InnerParams(law="classical")) == math.inf


@pytest.mark.parametrize("l0, k, k3, low, high", VALVE_ROWS)
def test_valve_fit_is_at_or_above_every_measured_limit(l0, k, k3, low, high):
    """Conservative: the fit never accepts a valve the bisection saw limit-cycling (and is within 12 %)."""
    fit = valve_frequency_limit(ObserverParams(bandwidth=float(l0)), InnerParams(k_1=float(k), k_2=float(k), k_3=float(k3)))
    assert low <= fit <= 1.12 * high


def test_checks_refuse_with_what_to_change():
    obs, inner = ObserverParams(), InnerParams()
    with pytest.raises(ParameterError, match="shorten the period"):
        check_control_period(6e-4, obs, inner)
    with pytest.raises(ParameterError, match="classical"):
        check_valve(2e-4, obs, inner, 150.0)
    check_valve(2e-4, obs, inner, math.inf)  # the static valve: nothing to check
    with pytest.raises(ParameterError, match="raise it"):
        check_damping(OuterParams(damping_mode="fixed", impedance=ImpedanceParams(damping=10.0)), 2e4)


def test_an_integral_too_fast_for_the_valve_is_refused_not_designed_around():
    """At 100 Hz the automatic design keeps its margins up to w_i ~ 15 rad/s; past that no K_x does (the
    integral's phase lag at the crossover), and the 10 1/s fallback rings (modelled 9.7 dB / 35 deg): refused."""
    from dataclasses import replace

    from hydraulic_loading.core.control.position.loop_model import (
        TARGET_PHASE_MARGIN_DEG,
        automatic_design,
        automatic_design_status,
        classical_margins,
    )

    obs = ObserverParams()
    inner = InnerParams(law="classical", valve_natural_frequency=100.0, valve_damping_ratio=0.7,
                        command_filter_bandwidth=600.0)
    check_valve(2e-4, obs, inner, 100.0)  # the default w_i = 10 rad/s
    check_valve(2e-4, obs, replace_leaves(inner, {"classical.position_integral": 15.0}), 100.0)
    fast = replace_leaves(inner, {"classical.position_integral": 20.0})
    assert not automatic_design_status(fast, 2e-4)[2]
    kx, kp = automatic_design(fast, 2e-4)
    assert classical_margins(fast, 2e-4, kx, kp).phase_margin_deg < TARGET_PHASE_MARGIN_DEG - 20.0
    with pytest.raises(ParameterError, match=r"lower inner\.classical\.position_integral"):
        check_valve(2e-4, obs, fast, 100.0)
    check_valve(2e-4, obs, replace(fast, valve_natural_frequency=150.0), 150.0)  # a faster valve allows it


def test_the_force_integral_is_refused_at_the_position_commands_bandwidth():
    from hydraulic_loading.core.params import OuterParams
    from hydraulic_loading.core.validation.stability import check_force_integral, check_force_law, force_integral_limit

    inner = InnerParams(command_filter_bandwidth=500.0)
    limit = force_integral_limit(inner)
    assert limit == pytest.approx(500.0 * math.sqrt(2.0**0.25 - 1.0))  # the filter's -3 dB point, 217 rad/s
    check_force_integral(OuterParams(scheduled=ScheduledParams(integral_bandwidth=0.99 * limit, bandwidth=1e3)),
                         inner)
    with pytest.raises(ParameterError, match=r"outer\.scheduled\.integral_bandwidth") as err:
        check_force_integral(OuterParams(scheduled=ScheduledParams(integral_bandwidth=limit, bandwidth=1e3)), inner)
    assert "217 rad/s" in str(err.value) and "inner.command_filter_bandwidth" in str(err.value)
    fixed = OuterParams(damping_mode="fixed", scheduled=ScheduledParams(integral_bandwidth=1e3))
    check_force_law(2e-4, fixed, inner, 2e4)  # the paper's laws have no force integral
    # capped at the impedance bandwidth (150 rad/s by default): any integral setting runs at most there
    check_force_integral(OuterParams(scheduled=ScheduledParams(integral_bandwidth=1e3)), inner)
    with pytest.raises(ParameterError, match=r"outer\.scheduled\.bandwidth: .*capped at") as err:
        check_force_integral(OuterParams(scheduled=ScheduledParams(integral_bandwidth=1e3, bandwidth=limit)), inner)


@pytest.mark.slow
def test_the_force_integral_check_refuses_what_rings_and_passes_what_holds():
    """100 Hz valve (command filter 500 rad/s, limit 217 rad/s), ideal sensors, the 4.4 sine over 2-4 s, impedance
    bandwidth 300 rad/s so the cap stays out of the way: an integral of 200 rad/s holds (measured 0.005 N), 250
    rad/s rings (measured 2.4 N); at the default impedance bandwidth, 150 rad/s, an integral set to 1000 runs at
    150 and holds (measured 0.005 N) and passes the check; so does the 100 Hz profile's 300 rad/s at R1."""
    from dataclasses import replace

    from hydraulic_loading.runs.offline import simulate
    from hydraulic_loading.scenarios import ScenarioError, load_scenario, rig_profile

    over = {**rig_profile(valve="100hz"), "sine_start": 2.0, "duration": 4.0}
    config, _ = load_scenario("sine", over)
    errors = {}
    for impedance, integral in ((300.0, 200.0), (300.0, 250.0), (150.0, 1000.0), (150.0, 150.0)):
        scheduled = replace(config.outer.scheduled, bandwidth=impedance, integral_bandwidth=integral)
        outer = replace(config.outer, scheduled=scheduled)  # past the check
        errors[impedance, integral] = simulate(replace(config, outer=outer)).metrics["headline"]["max_error_n"]
    assert errors[300.0, 200.0] < 0.05 and errors[300.0, 250.0] > 1.0 and errors[150.0, 1000.0] < 0.05, errors
    assert errors[150.0, 1000.0] == errors[150.0, 150.0]  # the cap: 1000 runs as the impedance's 150
    fast = {**over, "outer.scheduled.bandwidth": 300.0}
    load_scenario("sine", {**fast, "outer.scheduled.integral_bandwidth": 200.0})
    with pytest.raises(ScenarioError, match="limit-cycles"):
        load_scenario("sine", {**fast, "outer.scheduled.integral_bandwidth": 250.0})
    load_scenario("sine", {**over, "outer.scheduled.integral_bandwidth": 1000.0})
    load_scenario("sine", {**rig_profile("realistic", "100hz")})


def test_the_tracking_integral_is_refused_at_the_position_loops_crossover():
    """The tracking integral closes a first-order loop around the position loop: with the classical law the limit
    is its modelled gain crossover (97 rad/s with the 100 Hz valve, 157 with the 150 Hz one), with backstepping the
    command filter's -3 dB point; the fixed law has no tracking integral to check."""
    from hydraulic_loading.core.validation.stability import (
        check_force_law,
        check_tracking_integral,
        force_integral_limit,
        tracking_integral_limit,
    )
    from hydraulic_loading.scenarios import load_scenario, rig_profile

    c100, _ = load_scenario("constant_force", {**rig_profile("realistic", "100hz")})
    c150, _ = load_scenario("constant_force", {**rig_profile("realistic", "realistic")})
    limit = tracking_integral_limit(2e-4, c100.inner)
    assert limit == pytest.approx(97.0, rel=0.02)
    assert tracking_integral_limit(2e-4, c150.inner) == pytest.approx(157.0, rel=0.02)
    assert tracking_integral_limit(2e-4, InnerParams()) == force_integral_limit(InnerParams())  # backstepping
    assert c100.outer.hold.tracking_bandwidth < limit / 4  # the profile's 20 rad/s, well below
    check_tracking_integral(2e-4, OuterParams(hold=HoldParams(tracking_bandwidth=0.99 * limit)), c100.inner)
    with pytest.raises(ParameterError, match=r"outer\.hold\.tracking_bandwidth") as err:
        check_tracking_integral(2e-4, OuterParams(hold=HoldParams(tracking_bandwidth=limit)), c100.inner)
    assert "97 rad/s" in str(err.value) and "lower" in str(err.value)
    check_force_law(2e-4, OuterParams(damping_mode="fixed", hold=HoldParams(tracking_bandwidth=1e3)), c100.inner, 2e4)
