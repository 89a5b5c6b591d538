"""The fault matrix (hydraulic_loading/runs/fault_matrix.py): every injected fault and every limit, offline.

For each row: the expected detector trips, its action comes within the stated bound of the onset,
the final action and whether the run ended are as specified, and the true contact force never
exceeds the programme's highest level by more than the stated margin. docs/safety.md's fault matrix is
printed from the same definitions (`python -m hydraulic_loading.runs.fault_matrix`).
"""

from __future__ import annotations

import math

import pytest

from hydraulic_loading.core.control.safety import SafetySignals, SafetySupervisor
from hydraulic_loading.core.params import SafetyParams
from hydraulic_loading.runs.fault_matrix import CASES, run_case


@pytest.mark.slow
@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_fault_matrix_row(case):
    m = run_case(case)
    if case.detector is None:
        assert all(tr["action"] == "indicate" for tr in m.trips), m.trips
    else:
        assert m.detector == case.detector, m.trips
        assert m.action == case.action
        assert 0.0 <= m.time_to_action_s <= case.bound_s + 1e-9, m.time_to_action_s
    assert m.final_action == case.final_action, m.trips
    assert m.run_ended == case.ends_run
    assert m.excursion_n <= case.max_excursion_n


def _signals(**kw):
    base = dict(time=1.0, force=1000.0, force_reference=1000.0, position=0.14, velocity=0.0, pressure_a=6e6,
                pressure_b=4e6, valve_saturated=False, stiffness_estimate=23000.0, in_contact=True)
    base.update(kw)
    return SafetySignals(**base)


def test_actions_latch_by_severity_until_reset():
    sup = SafetySupervisor(SafetyParams(pressure_high=5e6))
    assert sup.step(2e-4, _signals()) == "indicate"  # P_A above 5 MPa
    assert sup.step(2e-4, _signals(position=0.5)) == "stop"  # stroke end
    assert sup.step(2e-4, _signals()) == "stop"  # latched
    sup.reset()
    assert sup.action == "none" and len(sup.trips) == 2  # the history stays
    assert sup.step(2e-4, _signals(pressure_a=4e6)) == "none"


def test_enforce_false_only_indicates():
    sup = SafetySupervisor(SafetyParams(enforce=False))
    assert sup.step(2e-4, _signals(position=0.5)) == "indicate"
    assert sup.trips[0].source == "position high"


def test_invalid_samples_are_counted_and_trip_validity():
    sup = SafetySupervisor(SafetyParams())
    assert sup.sample_ok(0.0, 0.1, 10.0, 5e6, 5e6, 2e-4)
    assert not sup.sample_ok(0.0, 0.1, math.inf, 5e6, 5e6, 2e-4)
    assert not sup.sample_ok(0.0, 5.0, 10.0, 5e6, 5e6, 2e-4)  # 5 m: out of the physical range
    assert sup.invalid_samples == 2 and sup.action == "stop"


def test_trip_reports_the_cycle_count():
    sup = SafetySupervisor(SafetyParams(), cycle_counter=lambda t: math.floor(2 * t))
    sup.step(2e-4, _signals(time=3.3, force=5000.0))
    assert sup.trips[0].cycles == 6 and sup.action == "unload"


@pytest.mark.slow
def test_trips_are_in_the_bag_and_the_report(tmp_path):
    from hydraulic_loading.analysis.analyze import analyze_bag, write_report
    from hydraulic_loading.bags.offline_bag import write_run
    from hydraulic_loading.runs.offline import simulate
    from hydraulic_loading.scenarios import load_scenario

    config, _ = load_scenario("constant_force", {"duration": 1.2, "fault.kind": "nan_value", "fault.start": 1.0})
    bag = write_run(simulate(config), tmp_path / "run")
    result = analyze_bag(bag)
    trips = result["summary"]["safety_trips"]
    assert trips and trips[0]["source"] == "invalid force" and trips[0]["action"] == "stop"
    assert abs(trips[0]["time_s"] - 1.0) < 1e-9
    assert "## Safety trips" in write_report(result, tmp_path / "rep").read_text()


def test_a_diverging_estimate_stops_the_run_and_the_cli_says_so(capsys):
    """An observer at 1e36 m/s (an unstable setting, a numerical failure) is a stop, whatever else trips;
    the command exits 4 for such a run (it must not end 'ok')."""
    from hydraulic_loading.cli.common import _diverged

    sup = SafetySupervisor(SafetyParams())
    assert sup.step(2e-4, _signals(velocity=1e36)) == "stop"
    assert sup.trips[0].source == "estimate diverged"
    assert sup.step(2e-4, _signals(stiffness_estimate=math.nan)) == "stop"
    assert _diverged({"trips": [{"source": "estimate diverged"}]}) == 4
    assert "diverged" in capsys.readouterr().err
    assert _diverged({"trips": [{"source": "velocity high"}]}) == 0


def test_a_fracture_holds_the_piston_where_it_is_and_ends_the_procedure_at_its_cycle(tmp_path):
    """A specimen breaks at 1.2 s: position hold at the piston (not an unload toward the stroke end, not the command
    that ran ahead into the space the specimen left); in 10 Hz cycles the procedure records the cycle and ends."""
    import numpy as np

    from hydraulic_loading.cli.common import procedure_overrides
    from hydraulic_loading.runs.offline import simulate
    from hydraulic_loading.scenarios import load_scenario

    fault = {"duration": 2.0, "fault.kind": "fracture", "fault.start": 1.2}
    config, _ = load_scenario("constant_force", fault)
    r = simulate(config)
    s = r.series
    fracture = next(tr for tr in r.extra["trips"] if tr["source"] == "fracture")
    assert fracture["action"] == "hold" and r.extra["safety_action"] == "hold" and r.ran_s == pytest.approx(2.0)
    after = s["time"] >= fracture["time"]
    x_trip = float(s["position"][after][0])
    # for the 0.8 s after it the piston stays within 0.3 mm of where it was (its speed at the trip carries it that
    # far at most) and ends where it was
    assert np.max(np.abs(s["position"][after] - x_trip)) < 3e-4 and abs(s["position"][-1] - x_trip) < 1e-5

    path = tmp_path / "p.yaml"
    path.write_text("steps:\n  - {ramp: {level: 600, duration: 0.5}}\n"
                    "  - {cycles: {mean: 600, amplitude: 200, frequency: 10}}\n")
    config, _ = load_scenario("constant_force", {**procedure_overrides(str(path), {}), **fault})
    r = simulate(config)
    procedure = r.extra["procedure"]
    assert procedure["ended"] == f"specimen failure (fracture) at cycle {procedure['failure_cycle']:g}"
    assert procedure["failure_cycle"] == 7  # 0.7 s of 10 Hz cycles after the 0.5 s ramp
    fracture = next(tr for tr in r.extra["trips"] if tr["source"] == "fracture")
    assert r.ran_s == pytest.approx(fracture["time"] + config.run.control_period, abs=1e-9)  # the test ended there
