"""Safety supervisor (core.control.safety): limits trip once and latch, the most severe action wins, enforce off only
indicates, invalid samples are refused."""

import math

from hydraulic_loading.core.control.safety import SafetySignals, SafetySupervisor
from hydraulic_loading.core.params import SafetyParams

DT = 2e-4


def _signals(t, **kw):
    base = dict(time=t, force=1000.0, force_reference=1000.0, position=0.14, velocity=0.0, pressure_a=6e6,
                pressure_b=4e6, valve_saturated=False, stiffness_estimate=23000.0, in_contact=True, force_noise=1.0)
    return SafetySignals(**{**base, **kw})


def test_nominal_signals_do_not_trip():
    sup = SafetySupervisor(SafetyParams())
    for k in range(5000):
        assert sup.step(DT, _signals(k * DT)) == "none"
    assert sup.trips == []


def test_a_limit_trips_once_latches_and_the_worst_action_wins():
    sup = SafetySupervisor(SafetyParams())
    sup.step(DT, _signals(0.0, velocity=2.0))  # velocity limit 1.5 m/s: hold
    assert sup.action == "hold"
    sup.step(DT, _signals(DT, velocity=2.0, position=0.35))  # stroke end: stop
    sup.step(2 * DT, _signals(2 * DT))  # back to normal: the action stays latched
    assert sup.action == "stop" and [t.source for t in sup.trips] == ["velocity high", "position high"]
    sup.reset()
    assert sup.action == "none"


def test_enforce_off_only_indicates():
    sup = SafetySupervisor(SafetyParams(enforce=False))
    sup.step(DT, _signals(0.0, position=0.35))
    assert sup.action == "indicate" and sup.trips[0].action == "indicate"


def test_invalid_samples_are_refused():
    sup = SafetySupervisor(SafetyParams())
    assert sup.sample_ok(0.0, 0.1, 10.0, 5e6, 5e6)
    assert not sup.sample_ok(DT, math.nan, 10.0, 5e6, 5e6)
    assert not sup.sample_ok(2 * DT, 0.1, 10.0, math.inf, 5e6)


def test_the_chatter_detector_trips_on_a_limit_cycle_not_on_a_step():
    from hydraulic_loading.core.control.safety import SafetySignals, SafetySupervisor
    from hydraulic_loading.core.params import SafetyParams

    def run(voltages):
        sup = SafetySupervisor(SafetyParams())
        for k, u in enumerate(voltages):
            sup.step(2e-4, SafetySignals(k * 2e-4, 0.0, 0.0, 0.0, 0.0, 5e6, 5e6, False, 2e4, False, valve_voltage=u))
        return [t.source for t in sup.trips]

    assert run([0.0] * 10 + [9.5] * 500) == []  # the approach's jump to the rail
    assert run([0.1 * ((-1) ** k) for k in range(2000)]) == []  # 0.2 V of chatter: below the 1 V limit
    assert run([5.0 * ((-1) ** k) for k in range(2000)]) == ["valve chatter"]  # rail to rail


def test_a_reading_frozen_while_the_piston_moves_is_a_stuck_sensor_on_every_channel():
    """The load cell and both chamber pressures: 25 identical readings while the piston travels more than 20 µm
    stop the run; the same readings with the piston still (a static hold) do not."""
    for channel in ("force", "pressure_a", "pressure_b"):
        sup = SafetySupervisor(SafetyParams())
        values = {"force": 1000.0, "pressure_a": 6e6, "pressure_b": 4e6}
        oks = []
        for k in range(40):
            varying = {name: v + 1e-3 * k for name, v in values.items() if name != channel}
            oks.append(sup.sample_ok(k * DT, 0.10 + 1e-5 * k, **{channel: values[channel]}, **varying))
        assert oks.index(False) == 25 and sup.trips[0].source == f"stuck {channel}" and sup.action == "stop"
        still = SafetySupervisor(SafetyParams())
        assert all(still.sample_ok(k * DT, 0.10, 1000.0, 6e6, 4e6) for k in range(100)) and still.trips == []
