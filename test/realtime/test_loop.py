"""The fixed-rate loop on a virtual clock: on time it is the offline loop; late ticks are counted, skipped samples
are the hardware's, and the overrun policy trips the supervisor."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from hydraulic_loading.core.config import RigConfig
from hydraulic_loading.core.loop import ControlCore, RigLoop
from hydraulic_loading.hardware import HardwareError
from hydraulic_loading.realtime.loop import FixedRateLoop, LoopParams
from hydraulic_loading.realtime.virtual import LateHardware as SlowHardware
from hydraulic_loading.realtime.virtual import VirtualClock

T = 2e-4


def _run(cost: Callable[[int], float], duration: float = 0.2, **loop: object):
    cfg = RigConfig().with_values({"duration": duration, "sensors.force_noise_std": 1.0, "plant.seed": 1})
    clock = VirtualClock()
    hw = SlowHardware(clock, cost)
    hw.configure(cfg)
    core = ControlCore(cfg)
    voltages: list[float] = []
    rt = FixedRateLoop(hw, core, LoopParams(spin_margin=0.0, **loop),  # type: ignore[arg-type]
                       on_tick=lambda k, hs, o, e, v: voltages.append(v.voltage), clock=clock, sleep=clock.sleep)
    return rt, rt.run(duration), voltages, cfg, core


def test_a_loop_on_time_with_no_delay_is_the_offline_loop_and_a_delay_acts_on_the_plant():
    _, st, voltages, cfg, _ = _run(lambda k: 0.0)
    ref = RigLoop(cfg)
    offline = [ref.step().valve.voltage for _ in range(cfg.run.steps)]
    assert st.ticks == cfg.run.steps and st.misses == 0 and st.skipped_samples == 0
    assert voltages == offline
    _, st, delayed, _, _ = _run(lambda k: 0.3 * T)  # each command written 0.3 T after its sample
    assert st.misses == 0 and min(st.cycle) == pytest.approx(0.3 * T)
    assert delayed[0] == offline[0] and delayed[1] != offline[1]  # the plant saw the old command for 0.3 T


def test_ticks_late_in_a_row_trip_the_overrun_action_at_the_nth():
    late = set(range(100, 110))  # ten reads that take 1.2 periods each
    _, st, _, _, core = _run(lambda k: 1.2 * T if k in late else 0.1 * T, overrun_misses=5, overrun_action="hold")
    assert st.misses >= 5 and st.overrun_trips == 1
    trip = core.outer_stage.supervisor.trips[0]
    assert trip.source == "overrun" and trip.action == "hold"
    assert core.outer_stage.supervisor.action == "hold"


def test_a_stall_is_skipped_samples_and_trips_at_once():
    _, st, _, _, core = _run(lambda k: 50e-3 if k == 300 else 0.1 * T, stall_time=0.01)
    assert st.skipped_samples == pytest.approx(50e-3 / T, abs=2)  # the hardware sampled on without the loop
    assert st.overrun_trips == 1
    trip = core.outer_stage.supervisor.trips[0]
    assert trip.message.startswith("control loop stalled") and trip.time == pytest.approx(301 * T + 50e-3, abs=2 * T)


def test_late_ticks_below_the_policy_do_not_trip():
    _, st, _, _, core = _run(lambda k: 1.2 * T if k in (50, 200) else 0.1 * T, overrun_misses=3)
    assert st.misses == 2 and st.overrun_trips == 0 and core.outer_stage.supervisor.trips == []


def test_a_hardware_error_ends_the_run_with_the_valve_written_null():
    class Failing(SlowHardware):
        def read(self, t: float):  # type: ignore[no-untyped-def]
            if self.reads == 40:
                raise HardwareError("DAQ timeout")
            return super().read(t)

    cfg = RigConfig().with_values({"duration": 0.05})
    clock = VirtualClock()
    hw = Failing(clock, lambda k: 0.1 * T)
    hw.configure(cfg)
    writes: list[float] = []
    real_write = hw.write
    hw.write = lambda t, u: (writes.append(u), real_write(t, u))  # type: ignore[method-assign]
    rt = FixedRateLoop(hw, ControlCore(cfg), LoopParams(spin_margin=0.0), clock=clock, sleep=clock.sleep)
    st = rt.run(0.05)
    assert rt.stop_reason == "hardware read failed: DAQ timeout" and st.ticks == 40
    assert writes[-1] == 0.0 and not hw.active


def test_a_stall_shorter_than_the_stall_time_is_counted_but_does_not_trip():
    _, st, _, _, _ = _run(lambda k: 5e-3 if k == 300 else 0.1 * T, stall_time=0.01)
    assert st.skipped_samples == pytest.approx(5e-3 / T, abs=2) and st.overrun_trips == 0


class _DeviceClock(SlowHardware):
    """A device that samples on its own clock, 0.9 T out of phase with the loop's: ``read`` blocks until its next
    sample (the virtual clock moves to it), as the topics bridge's does."""

    paces_the_loop = True

    def read(self, t: float):
        self.clock.now = max(self.clock.now, (self.reads + 0.9) * T)
        return super().read(self.clock.now)


def test_a_device_that_paces_the_loop_is_answered_one_compute_time_after_each_sample():
    cfg = RigConfig().with_values({"duration": 0.1})
    clock = VirtualClock()
    hw = _DeviceClock(clock, lambda k: 0.2 * T)  # each read -> write takes 0.2 T
    hw.configure(cfg)
    written: list[float] = []
    rt = FixedRateLoop(hw, ControlCore(cfg), LoopParams(spin_margin=0.0), clock=clock, sleep=clock.sleep,
                       on_tick=lambda k, hs, o, e, v: written.append(clock.now))
    st = rt.run(0.1)
    # every sample controlled, none skipped, each command 0.2 T after its sample; the deadline is a period after
    # the sample came (on the loop's own deadlines every command, 1.1 T after its tick, would be a miss)
    assert st.ticks == cfg.run.steps and st.misses == 0 and st.skipped_samples == 0 and st.overrun_trips == 0
    assert all(w == pytest.approx((j + 1.1) * T) for j, w in enumerate(written))
