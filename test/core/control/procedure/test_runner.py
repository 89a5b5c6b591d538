"""The procedure runner on a synthetic rig whose force follows F_r: the clock, the steps, the end conditions."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hydraulic_loading.core.control.procedure import ProcedureRunner, ProcedureSignals, State, load_procedure
from hydraulic_loading.core.fatigue import BasquinCurve, detect_reversals, miner_damage, rainflow_cycles

DT = 1e-3
NOISE = 0.5  # N, the load cell's


def _runner(tmp_path: Path, text: str) -> ProcedureRunner:
    path = tmp_path / "p.yaml"
    path.write_text(text)
    return ProcedureRunner(load_procedure(path))


def _drive(r: ProcedureRunner, seconds: float, *, action=lambda t: "none", stiffness=lambda t, n: 1e5,
           requests: dict[float, str] | None = None, seed: int = 0) -> dict[str, np.ndarray]:
    """Run the runner for ``seconds`` with a force that follows F_r plus the load cell's noise."""
    rng = np.random.default_rng(seed)
    out: dict[str, list[float]] = {"t": [], "ref": [], "force": [], "cycles": []}
    pending = dict(requests or {})
    for k in range(int(round(seconds / DT))):
        t = k * DT
        for when in [w for w in pending if w <= t]:
            r.request(pending.pop(when))
        ref = r.value(t)
        force = ref + NOISE * rng.standard_normal()
        k_now = stiffness(t, r.cycles(t))
        position = 0.1 + (ref + 100.0) / k_now  # the specimen: x_p = x_e + F / K (the reading's noise is the cell's)
        r.advance(DT, ProcedureSignals(t, force, position, k_now, True, NOISE, action(t), ref))
        for key, v in (("t", t), ("ref", ref), ("force", force), ("cycles", r.cycles(t))):
            out[key].append(v)
        if r.finished:
            break
    return {k: np.asarray(v) for k, v in out.items()}


BLOCKS = """
steps:
  - {name: preload, ramp: {level: 600, duration: 0.5}}
  - {name: low, cycles: {mean: 600, amplitude: 200, frequency: 10, count: 20, taper_in: 2, taper_out: 2}}
  - {name: high, cycles: {mean: 600, amplitude: 400, frequency: 10, count: 10}}
  - {name: back, ramp: {level: 0, duration: 0.5}}
"""


def test_steps_run_in_order_with_their_cycles_counted_and_taper_cycles_apart(tmp_path):
    r = _runner(tmp_path, BLOCKS)
    s = _drive(r, 10.0)
    assert r.ended == "completed"
    low, high = r.records[1], r.records[2]
    assert (low.taper_in_cycles, low.cycles, low.taper_out_cycles) == (2, 20, 2) and high.cycles == 10
    assert r.cycles(0.0) == 30  # full-amplitude cycles only
    # the programme's own time: 0.5 + 2.4 + 1.0 + 0.5 s, to a sample
    assert s["t"][-1] == pytest.approx(4.4, abs=2 * DT)
    # bumpless: no step of F_r larger than the steepest slope (400 N at 10 Hz) over one sample
    assert np.max(np.abs(np.diff(s["ref"]))) <= 2 * math.pi * 10 * 400 * DT * 1.01
    # the cycles of the measured force: rainflow of its reversals (a 12 sigma gate) counts what was programmed
    cycles = rainflow_cycles([rv.value for rv in detect_reversals(s["t"], s["force"], 12 * NOISE)])
    # the high block's 10: 9 of 800 N between its peaks and valleys, 1 paired with the test's whole 0 -> 1000 N
    assert sum(c.count for c in cycles if c.range > 760.0) == pytest.approx(10.0, abs=1e-9)
    assert sum(c.count for c in cycles if abs(c.range - 400.0) < 20.0) == pytest.approx(20.0, abs=1.0)
    assert r.measured.rainflow.cycles == pytest.approx(sum(c.count for c in cycles), abs=1.0)


def test_the_clock_pauses_in_an_interlock_and_returns_bumplessly(tmp_path):
    hold = (1.5, 2.5)  # the supervisor holds for 1 s in the low block; its law holds F_r where it was
    r = _runner(tmp_path, BLOCKS)
    s = _drive(r, 10.0, action=lambda t: "hold" if hold[0] <= t < hold[1] else "none")
    assert r.ended == "completed" and r.cycles(0.0) == 30  # no cycle lost or counted twice
    during = (s["t"] > hold[0] + 2 * DT) & (s["t"] < hold[1])
    assert np.ptp(s["ref"][during]) == 0.0 and np.ptp(s["cycles"][during]) == 0.0
    # the return to the programme: at most return_rate x dt a sample, so the end is 1 s and the return later
    assert np.max(np.abs(np.diff(s["ref"]))) <= 2 * math.pi * 10 * 400 * DT * 1.01
    assert s["t"][-1] == pytest.approx(5.4, abs=0.1)


def test_an_unload_condition_ramps_to_zero_holds_and_resumes_on_request(tmp_path):
    r = _runner(tmp_path, """
unload_rate: 1000
steps:
  - {ramp: {level: 800, duration: 1.0}, end: [{force_above: 500, action: unload}]}
  - {dwell: {duration: 0.5}}
""")
    s = _drive(r, 4.0, requests={2.0: "resume"})
    fired = int(np.argmax(s["force"] >= 500))
    assert r.records[0].events and "force_above 500: unloading" in r.records[0].events[0][1]
    slope = np.diff(s["ref"][fired + 1: fired + 400]) / DT
    assert np.allclose(slope, -1000.0, atol=1e-6)  # unload_rate
    held = (s["t"] > 1.2) & (s["t"] < 2.0)
    assert np.all(s["ref"][held] == 0.0)
    assert r.ended == "completed" and s["ref"].max() <= 800.0  # back up at return_rate, on to the dwell


def test_a_stiffness_drop_ends_the_test_at_the_first_cycle_whose_stiffness_is_below(tmp_path):
    r = _runner(tmp_path, """
stiffness_reference: {skip: 5, cycles: 10}
end: [{stiffness_drop_pct: 10, action: stop}]
steps:
  - {ramp: {level: 600, duration: 0.2}}
  - {cycles: {mean: 600, amplitude: 200, frequency: 10}}
""")
    # a specimen whose stiffness falls 0.5 % at each cycle boundary from cycle 40 on (cycles of the cycles step: it
    # starts at 0.2 s), constant within a cycle
    def k(t: float, n: float) -> float:
        cycle = math.floor((t - 0.2) * 10.0 + 1e-9)
        return 1e5 * (1.0 - 0.005 * max(0, cycle - 40))
    _drive(r, 20.0, stiffness=k)
    # cycle c (c = 1, 2, ...) has 1e5 (1 - 0.005 (c - 1 - 40)): 10 % down first at c = 61; its least-squares slope of
    # F over x_p is that stiffness to the load cell's noise
    assert r.ended is not None and r.ended.startswith("stiffness_drop_pct 10")
    assert r.failure_cycle is None and r.cycles(0.0) == 61


def test_a_damage_condition_ends_at_the_first_cycle_whose_miner_sum_reaches_it(tmp_path):
    curve = BasquinCurve(2.0e4, -0.5)
    target = 60.0 / curve.cycles_to_failure(200.0)  # about 60 cycles of 600 +- 200 N, the start-up's half cycles too
    r = _runner(tmp_path, f"""
sn_curve: {{strength_coefficient: 2.0e+4, exponent: -0.5}}
end: [{{damage: {target!r}, action: stop}}]
steps:
  - {{ramp: {{level: 600, duration: 0.2}}}}
  - {{cycles: {{mean: 600, amplitude: 200, frequency: 10}}}}
""")
    s = _drive(r, 20.0)
    assert r.ended is not None and r.ended.startswith("damage")

    def damage_until(t_end: float) -> float:  # the library's count of the reversals confirmed by t_end
        keep = s["t"] <= t_end
        revs = detect_reversals(s["t"][keep], s["force"][keep], 12 * NOISE)[:-1]  # the last is not confirmed
        return miner_damage(rainflow_cycles([v.value for v in revs]), curve)

    end = float(s["t"][-1])
    assert r.measured.damage == pytest.approx(damage_until(end), rel=1e-9)
    assert damage_until(end) >= target > damage_until(end - 0.06)  # half a cycle earlier it had not
    assert 55 <= r.cycles(0.0) <= 60


def test_an_operator_request_ends_the_step_and_a_failure_ends_the_procedure(tmp_path):
    r = _runner(tmp_path, """
steps:
  - {ramp: {level: 100, duration: 0.1}}
  - {dwell: {}, end: [{operator: true}]}
  - {cycles: {mean: 100, amplitude: 50, frequency: 5}}
""")
    _drive(r, 1.0, requests={0.5: "end_step"})
    assert r.records[1].end == "operator request" and r.index == 2 and r.state == State.RUNNING
    r.advance(DT, ProcedureSignals(1.0, 100.0, 0.1, 1e5, True, NOISE, "unload", 100.0, failure="fracture"))
    assert r.finished and r.ended is not None and r.ended.startswith("specimen failure (fracture) at cycle")
    assert r.status_log[-1][1]["state"] == State.ENDED
