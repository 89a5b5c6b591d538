"""The test phases (core.control.force.phases): each transition of the machine, and the shell driving it."""

import pytest

from hydraulic_loading.core.control.force.controller import ImpedanceController
from hydraulic_loading.core.control.force.phases import Phase, PhaseMachine
from hydraulic_loading.core.control.spectra import build_spectrum
from hydraulic_loading.core.params import EstimatorParams, OuterParams, SafetyAction, SpectrumParams, TareParams

DT = 1e-3
STILL = (500.0, 0.0, 0.0, 0.0)  # F_r and its derivatives: a static programme
BAND = 2.0


def _judge(m: PhaseMachine, n: int, reference=STILL, in_contact=True, error=0.0, unloading=False, known=True):
    for _ in range(n):
        state = m.judge(DT, reference, in_contact, error, BAND, unloading, known)
    return state


def test_free_space_is_the_approach_and_contact_is_loading():
    m = PhaseMachine(hold_time=0.5)
    assert _judge(m, 3, in_contact=False).phase == Phase.APPROACH
    assert _judge(m, 1, reference=(500.0, 100.0, 0.0, 0.0)).phase == Phase.CONTACT  # a moving programme


def test_a_static_hold_begins_once_the_force_has_settled_for_hold_time():
    m = PhaseMachine(hold_time=0.5)
    n = 1
    while _judge(m, 1).phase == Phase.CONTACT:
        n += 1
    assert n * DT == pytest.approx(0.5 + DT, abs=1.5 * DT)  # the first sample has no previous F_r to compare
    assert not m.state.settled_before  # a law acts on the samples before this one: from the next sample on
    assert _judge(m, 1).settled_before


def test_the_hold_takes_noise_within_twice_the_band_and_ends_beyond_it_or_on_a_step():
    m = PhaseMachine(hold_time=0.5)
    _judge(m, 600)
    assert _judge(m, 1, error=1.5 * BAND).phase == Phase.STATIC_HOLD  # beyond the band, within twice it
    assert _judge(m, 1, error=2.5 * BAND).phase == Phase.CONTACT
    _judge(m, 600)
    assert _judge(m, 1, reference=(700.0, 0.0, 0.0, 0.0)).phase == Phase.CONTACT  # a step
    assert m.state.static_before and not m.state.static  # the step is judged static from the sample after it
    assert _judge(m, 1, reference=(700.0, 0.0, 0.0, 0.0)).static


def test_a_streamed_reference_is_static_only_once_unchanged_for_hold_time():
    m = PhaseMachine(hold_time=0.5)
    assert not _judge(m, 400, known=False).static
    assert _judge(m, 101, known=False).static
    assert _judge(m, 2, known=True).static  # a known programme: from the sample after a change


def test_an_unload_is_its_own_phase_and_never_static():
    m = PhaseMachine(hold_time=0.5)
    _judge(m, 600)
    s = _judge(m, 1, unloading=True)
    assert s.phase == Phase.UNLOAD and not s.static and not s.still


def test_the_shell_enters_zero_and_held_without_advancing_the_hold():
    m = PhaseMachine(hold_time=0.5)
    _judge(m, 300)
    before = m.state.settle_time
    assert m.enter(Phase.HELD).phase == Phase.HELD
    assert m.state.settle_time == before


def _controller(**spectrum) -> ImpedanceController:
    spec = build_spectrum(SpectrumParams(**spectrum))
    return ImpedanceController(OuterParams(tare=TareParams(time=0.05)), EstimatorParams(), spec)


def test_the_shell_goes_zero_approach_contact_unload_held():
    """A pre-test zero, then free space; a load on the load cell is contact; a safety unload ramps to zero and
    then holds there."""
    c = _controller(level=100.0, start_time=0.1)
    t = 0.0
    for _ in range(50):
        c.step(DT, t, 0.0, 0.0)
        t += DT
    assert c.phase == Phase.ZERO
    for _ in range(100):
        c.step(DT, t, 0.0, 0.0)
        t += DT
    assert c.phase == Phase.APPROACH
    for _ in range(50):
        c.step(DT, t, 0.1, 100.0)
        t += DT
    assert c.phase == Phase.CONTACT
    c.set_action(SafetyAction.UNLOAD, t, 5000.0)
    c.step(DT, t, 0.1, 100.0)
    assert c.phase == Phase.UNLOAD
    for _ in range(30):  # 100 N at 5000 N/s: 20 ms
        t += DT
        out = c.step(DT, t, 0.1, 100.0)
    assert out.force_reference == 0.0
    c.step(DT, t + DT, 0.1, 100.0)
    assert c.phase == Phase.HELD
    c.set_action(SafetyAction.NONE, t, 5000.0)
    c.step(DT, t + 2 * DT, 0.1, 100.0)
    assert c.phase == Phase.CONTACT


@pytest.mark.parametrize("action", [SafetyAction.HOLD, SafetyAction.STOP])
def test_a_hold_or_stop_freezes_the_command(action):
    c = _controller(level=100.0)
    for k in range(100):
        out = c.step(DT, k * DT, 0.1, 100.0)
    c.set_action(action, 100 * DT, 5000.0)
    held = c.step(DT, 101 * DT, 0.1, 100.0)
    assert c.phase == Phase.HELD and held.position_command == out.position_command
