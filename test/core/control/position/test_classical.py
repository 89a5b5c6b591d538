"""Classical position law (core.control.position.classical) on a bench with a lagging servo valve."""

import itertools
import math
from dataclasses import replace

import pytest

from hydraulic_loading.core.bench.plant import BenchPlant
from hydraulic_loading.core.control.position.backstepping import BacksteppingController
from hydraulic_loading.core.control.position.classical import ClassicalPositionController
from hydraulic_loading.core.control.position.factory import build_position_controller
from hydraulic_loading.core.loop import ObserverStage
from hydraulic_loading.core.params import (
    ClassicalParams,
    InnerParams,
    NominalParams,
    ObserverParams,
    PlantParams,
    ValveParams,
    replace_leaves,
)

DT = 2e-4
FREE = PlantParams(disturbance_amplitude=0.0, initial_position=0.05, contact_position=0.9)
VALVE = ValveParams(natural_frequency=150.0)
INNER = InnerParams(valve_natural_frequency=150.0, command_filter_bandwidth=600.0,
                    classical=ClassicalParams(feedforward_adaptation=1000.0))  # as config/tuning/valve-realistic.yaml


def _run(controller, command, steps, plant_params=FREE, valve=VALVE):
    """Drive the inner loop alone with ``command(t)``; returns the plant and every (t, x_c, x, u)."""
    plant = BenchPlant(plant_params, valve=valve)
    observer = ObserverStage(ObserverParams())
    rows = []
    for k in range(steps):
        t = k * DT
        y = plant.measure()
        est = observer.step(DT, y.position)
        out = controller.step(DT, y.position, est, command(t), y.load_pressure)
        observer.applied(out.voltage, y.load_pressure)
        rows.append((t, out.position_command, plant.position, out.voltage))
        plant.step(DT, out.voltage)
        plant.time = (k + 1) * DT
    return plant, rows


def test_auto_picks_the_classical_law_for_a_lagging_valve_model():
    assert isinstance(build_position_controller(INNER, DT), ClassicalPositionController)
    assert isinstance(build_position_controller(InnerParams(), DT), BacksteppingController)
    assert isinstance(build_position_controller(replace(INNER, law="backstepping"), DT), BacksteppingController)


def test_classical_law_holds_a_150_hz_valve_where_backstepping_limit_cycles():
    """A 5 mm command step through a 150 Hz valve: the classical law settles with a quiet valve; the paper's
    backstepping rails the valve (the limit cycle the stability check refuses)."""
    def step(t):
        return 0.055

    _, rows = _run(ClassicalPositionController(INNER, DT), step, 2500)
    tail = rows[-1000:]
    assert max(abs(r[2] - 0.055) for r in tail) < 5e-6  # within 5 um of the command
    du = [b[3] - a[3] for a, b in itertools.pairwise(tail)]
    assert max(abs(d) for d in du) < 1e-3  # no chatter (ideal sensors)
    _, rows = _run(BacksteppingController(InnerParams()), step, 2500)
    assert sum(abs(r[3]) >= 9.99 for r in rows[-1000:]) > 300  # saturated a third of the time or more


def _tracking_error(rows):
    """Worst |x_c - x_p| over the last 2 000 steps, x_c(t_k+1) (the shaped command) against x_p(t_k+1)."""
    return max(abs(a[1] - b[2]) for a, b in zip(rows[-2000:], rows[-1999:], strict=False))


def test_feedforward_tracks_a_sine_through_the_valve_lag():
    """A 5 Hz, 2 mm sine: with the model and spool-lag feed-forward the shaped command is tracked within 2 %
    of the amplitude; without the spool-lag inverse (the model told the valve is static) the error is larger."""
    def sine(t):
        return 0.05 + 0.002 * math.sin(2 * math.pi * 5.0 * t)

    def worst(params):
        _, rows = _run(ClassicalPositionController(params, DT), sine, 5000)
        return _tracking_error(rows)

    with_inverse = worst(replace_leaves(INNER, {"classical.feedforward_adaptation": 0.0}))
    without = worst(replace_leaves(INNER, {"classical.feedforward_adaptation": 0.0, "classical.position_gain": 183.0,
                                           "classical.pressure_feedback": 2e-7, "valve_natural_frequency": 1e4}))
    assert with_inverse < 0.02 * 0.002
    assert with_inverse < 0.75 * without  # measured 1.7e-5 against 2.6e-5 m


@pytest.mark.slow
def test_adaptation_learns_a_flow_gain_error():
    """The bench's valve 20 % weaker than the model: the adapted velocity correction moves toward the +25 % it
    lacks and the tracking error falls to a third (at gamma_ff 1e4, so that 8 s show it; the profiles' 1000 is ten
    times slower)."""
    weak = replace(FREE, valve_flow_gain=FREE.valve_flow_gain * 0.8)

    def sine(t):
        return 0.05 + 0.005 * math.sin(2 * math.pi * 2.0 * t)

    fixed = ClassicalPositionController(replace_leaves(INNER, {"classical.feedforward_adaptation": 0.0}), DT)
    _, rows_fixed = _run(fixed, sine, 40000, plant_params=weak)
    ctrl = ClassicalPositionController(replace_leaves(INNER, {"classical.feedforward_adaptation": 1e4}), DT)  # 10x, 8 s
    _, rows = _run(ctrl, sine, 40000, plant_params=weak)
    assert 0.1 < ctrl.theta_velocity < 0.3  # measured 0.17 after 8 s
    assert _tracking_error(rows) < 0.5 * _tracking_error(rows_fixed)  # measured 2.9e-5 against 9.7e-5 m


def test_position_integral_rejects_the_flow_disturbance():
    """A held command against the bench's flow disturbance (eq. 40, at 0.5 Hz here to be quick): the P loop
    alone leaves the disturbance's velocity over K_x as position error; the integral (w_i 10 rad/s, the
    default) cuts it by about |s / (s + w_i)| = 0.3 (measured over the last second: 15 um against 50 um)."""
    disturbed = replace(FREE, disturbance_amplitude=PlantParams().disturbance_amplitude, disturbance_frequency=0.5)

    def worst(params):
        _, rows = _run(ClassicalPositionController(params, DT), lambda t: 0.052, 10000, plant_params=disturbed)
        return max(abs(r[1] - r[2]) for r in rows[-5000:])

    assert worst(INNER) < 0.4 * worst(replace_leaves(INNER, {"classical.position_integral": 0.0}))


def _traverse(ctrl, steps, plant_params=FREE):
    """35 mm at 0.7 m/s (the approach's speed) from 20 ms on, then held; yields (output, integral moved, plant)."""
    plant = BenchPlant(plant_params, valve=VALVE)
    observer = ObserverStage(ObserverParams())
    last = ctrl.integral
    for k in range(steps):
        y = plant.measure()
        est = observer.step(DT, y.position)
        out = ctrl.step(DT, y.position, est, 0.05 + 0.7 * min(max(k * DT - 0.02, 0.0), 0.05), y.load_pressure)
        observer.applied(out.voltage, y.load_pressure)
        plant.step(DT, out.voltage)
        yield out, ctrl.integral != last, plant
        last = ctrl.integral


def test_position_integral_holds_during_travel():
    """A 0.7 m/s traverse (the approach): the integral does not move while the shaped command is faster than
    ``integral_speed_limit``, so the traverse's lag is not wound up; once slow again it integrates."""
    fast_changes, slow_changes = 0, 0
    for out, moved, _ in _traverse(ClassicalPositionController(INNER, DT), 1500):
        if abs(out.velocity_command) > INNER.classical.integral_speed_limit:
            fast_changes += moved
        else:
            slow_changes += moved
    assert fast_changes == 0 and slow_changes > 100


def test_position_integral_holds_while_the_command_brakes():
    """The same traverse on a valve 20 % weaker than the model (the mismatched plant of issue 14): the piston
    lags, and where the shaped command brakes (|x_c''| above ``integral_acceleration_limit``) it is still
    catching up; an integral that ran there would wind that lag into an overshoot past the held position
    (measured: 13 um with the hold, 59 um without). It does not move while braking, and settles the same."""
    weak = replace(FREE, valve_flow_gain=0.8 * PlantParams().valve_flow_gain)
    target = 0.085

    def run(limit):
        ctrl = ClassicalPositionController(replace_leaves(INNER, {"classical.integral_acceleration_limit": limit}), DT)
        peak, moved_braking, v_prev = 0.0, 0, 0.0
        for out, moved, plant in _traverse(ctrl, 4000, weak):
            accel, v_prev = (out.velocity_command - v_prev) / DT, out.velocity_command
            moved_braking += moved and abs(accel) > 1.1 * limit
            peak = max(peak, plant.position - target)
        return peak, moved_braking, plant.position - target

    held, unheld = run(INNER.classical.integral_acceleration_limit), run(math.inf)
    assert held[1] == 0
    assert held[0] < 0.5 * unheld[0], (held, unheld)
    assert abs(held[2]) < 1e-6 and abs(unheld[2]) < 1e-6  # both settle on the command


def test_set_params_is_bumpless_and_keeps_the_adapted_state():
    ctrl = ClassicalPositionController(INNER, DT)
    _, rows = _run(ctrl, lambda t: 0.052, 2000)
    theta = ctrl.theta_velocity, ctrl.theta_pressure
    ctrl.set_params(replace_leaves(INNER, {"classical.pressure_highpass": 100.0, "command_filter_bandwidth": 500.0}))
    assert (ctrl.theta_velocity, ctrl.theta_pressure) == theta
    assert ctrl.filter.state[0] == pytest.approx(rows[-1][1])


def test_non_finite_input_is_refused():
    from hydraulic_loading.core.control.position.law import ControllerInputError

    ctrl = ClassicalPositionController(INNER, DT)
    with pytest.raises(ControllerInputError, match="non-finite"):
        ctrl.step(DT, math.nan, None, 0.05, 0.0)


def test_the_pressure_feedback_is_a_flow_demand_on_the_valve_branch_it_drives():
    """Near u = 0 under load the pressure feedback can flip the valve's sign; it is added to the flow demand
    before the square-root inversion, so the flow delivered, u sqrt(P_s - sign(u) P_L), stays linear in it
    across the flip (added as a voltage after the inversion it took the other branch's gain, 1.6x at 3 MPa:
    the ideal-bench sine's 4.4 max was 0.0045 N at each reversal, now 0.001 N)."""
    import copy

    from hydraulic_loading.core.control.position.observer import load_flow_input

    p_l, ps = 3.0e6, NominalParams().supply_pressure
    base = ClassicalPositionController(INNER, DT)
    base.step(DT, 0.05, None, 0.05, p_l)  # at rest under load: the demand is ~0, the high-pass state at p_l
    flows = []
    for dp in (-2e4, 0.0, 2e4):  # a pressure excursion: the high-passed feedback answers it at once
        c = copy.deepcopy(base)
        out = c.step(DT, 0.05, None, 0.05 + 2e-8, p_l + dp)  # a demand too small to outweigh the feedback
        flows.append(load_flow_input(out.voltage, p_l + dp, ps))
    low, mid, high = flows
    assert (low > 0.0) != (high > 0.0)  # the feedback flipped the valve's sign: the two branches are used
    assert abs(low + high - 2.0 * mid) < 1e-3 * abs(high - low)
