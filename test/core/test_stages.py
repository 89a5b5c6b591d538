"""The per-step stages (core.stages): each stage's defined safe action, the same in both runtimes."""

import math

from hydraulic_loading.core.bench.plant import SensorSample
from hydraulic_loading.core.control.position.observer import StateEstimate
from hydraulic_loading.core.params import (
    EstimatorParams,
    FaultParams,
    InnerParams,
    OuterParams,
    PlantParams,
    SafetyParams,
    SensorParams,
    SpectrumParams,
    ValveParams,
)
from hydraulic_loading.core.stages import BenchStage, Feedback, InnerStage, OuterStage

DT = 2e-4


def test_bench_nulls_a_non_finite_command_and_keeps_exact_sample_times():
    bench = BenchStage(PlantParams(), SensorParams(), ValveParams(), FaultParams(), DT)
    for k in range(3):
        y = bench.sample().sample
        assert y.time == k * DT
        assert bench.advance(math.nan if k == 1 else 1.0) == (0.0 if k == 1 else 1.0)
    assert bench.invalid_commands == 1 and bench.k == 3


def test_inner_stage_gives_valve_null_when_stopped_or_given_nan():
    inner = InnerStage(InnerParams(), DT)
    est = StateEstimate(0.0, 0.0, 0.0)
    stopped = inner.step(DT, 0.0, est, 0.01, (0.0, 0.0, 0.0), False, 0.0)
    assert stopped.voltage == 0.0 and inner.invalid_inputs == 0
    bad = inner.step(DT, 0.0, StateEstimate(0.0, math.nan, 0.0), 0.01, (0.0, 0.0, 0.0), True, 0.0)
    assert bad.voltage == 0.0 and inner.invalid_inputs == 1 and "non-finite" in inner.last_error
    good = inner.step(DT, 0.0, est, 0.01, (0.0, 0.0, 0.0), True, 0.0)
    assert good.voltage > 0.0  # a command ahead of the piston opens the valve


def test_outer_stage_keeps_the_last_valid_sample_and_stops_on_repeated_invalid_ones():
    outer = OuterStage(OuterParams(), EstimatorParams(), SpectrumParams(), SafetyParams())
    first = SensorSample(0.0, 0.01, 0.0, 5e6, 5e6)
    step = outer.step(DT, 0.0, first, Feedback())
    assert step.sample == first and step.run
    step = outer.step(DT, DT, SensorSample(DT, math.nan, 0.0, 5e6, 5e6), Feedback())
    assert step.sample == first  # the invalid sample is not given to the law
    assert outer.supervisor.invalid_samples == 1
    runs = [outer.step(DT, (k + 2) * DT, None, Feedback()).run for k in range(40)]  # a dropout: the watchdog
    assert outer.stopped and runs[-1] is False


def test_the_observer_stage_holds_the_last_valid_position_over_a_nan():
    """The graph's observer takes x_p straight from the sensor topic: a NaN must not reach the observer (it raised
    ObserverInputError and ended the composed process)."""
    import math

    from hydraulic_loading.core.params import ObserverParams
    from hydraulic_loading.core.stages import ObserverStage

    st = ObserverStage(ObserverParams())
    for _ in range(10):
        st.step(2e-4, 0.01)
    est = st.step(2e-4, math.nan)
    assert math.isfinite(est.position) and st.invalid_inputs == 1 and st.last_position == 0.01
    st.step(2e-4, 5.0)  # outside the LVDT's physical range
    assert st.invalid_inputs == 2



def test_a_sample_asked_for_twice_is_the_same_reading_and_the_run_stays_the_same():
    """A resent sample (the lockstep graph's watchdog resends when a command is late) is the one the sensors took:
    the noisy R1 readings of a bench asked twice per sample equal those of a bench asked once, sample by sample."""
    from hydraulic_loading.scenarios import load_scenario, rig_profile

    config, _ = load_scenario("constant_force", rig_profile("realistic"))
    once = BenchStage(config.plant, config.sensors, ValveParams(), FaultParams(), DT)
    twice = BenchStage(config.plant, config.sensors, ValveParams(), FaultParams(), DT)
    forces = []
    for k in range(200):
        a = once.sample()
        first = twice.sample()
        assert twice.sample() == first and a == first, k
        forces.append(a.sample.force)
        u = 2.0 * math.sin(0.05 * k)
        once.advance(u)
        twice.advance(u)
    assert len(set(forces)) > 20  # the load cell is noisy here: a second draw would differ
