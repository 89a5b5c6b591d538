"""The whole loop offline: each paper case and damping law converges, stays bounded, is reproducible."""

from dataclasses import replace

import numpy as np
import pytest

from hydraulic_loading.paper import CASES
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario


@pytest.mark.slow
@pytest.mark.parametrize("damping", ["fixed", "variable"])
@pytest.mark.parametrize("case", CASES)
def test_paper_case_converges(case, damping):
    # the paper's laws as published: limit detectors only indicate (they would hold the overshooting laws)
    config, _ = load_scenario(case, {"outer.damping_mode": damping, "safety.enforce": False})
    result = simulate(config)
    s = result.series
    u = s["valve_voltage"]
    assert np.all(np.isfinite(u)) and np.max(np.abs(u)) <= config.inner.valve_input_limit
    assert np.all(np.isfinite(s["force"])) and np.max(s["force"]) < 5e3  # no divergence
    if case == "sine":
        assert result.metrics["sine"]["max_error_n"] < 60.0  # bounded tracking of the 1 Hz sine
    else:
        events = result.metrics["events"]
        # the last event and the case's headline event reach < 0.05 N; earlier 2.5 s windows of the
        # step spectrum end while the fixed law's slow impedance pole (-5.1 rad/s) is still settling
        assert events[-1]["steady_state_error_n"] < 0.05, events[-1]
        assert result.metrics["headline"]["steady_state_error_n"] < 0.05
        contact = result.metrics["contact"]["contact_time_s"]
        for ev in events:
            # the bumpless approach takes F_r / B_d (0.04 m/s over 0.1 m at 200 N, 0.1 m/s at 500 N): settling
            # counts from contact, and the step spectrum's first 2.5 s window ends 1.6 s after contact, with
            # the slow pole's remainder still ~1 % of the level
            approach = ev["kind"] == "approach"
            sse = ev["steady_state_error_n"]  # null: not settled before the last 1 s of the window
            assert (approach and sse is None) or sse < (0.02 * ev["level_after"] if approach else 0.5), ev
            start = contact if approach else 0.0
            assert ev["settling_time_s"] is not None and ev["settling_time_s"] - start < 2.0, ev


def test_seeded_noise_run_is_reproducible():
    config, _ = load_scenario("constant_force", {"duration": 0.5, "sensors.force_noise_std": 0.05,
                                                  "sensors.position_noise_std": 5e-7, "plant.seed": 7})
    a, b = simulate(config), simulate(config)
    for name in a.series:
        assert np.array_equal(a.series[name], b.series[name]), name
    other = simulate(replace(config, plant=replace(config.plant, seed=8)))
    assert not np.array_equal(a.series["force"], other.series["force"])


@pytest.mark.slow
def test_stiffness_jump_is_the_physical_floor():
    """At fixed position F_1 jumps with K_m: 25000 / 23077 - 1 = 8.33 % (E17); no law can do less."""
    config, _ = load_scenario("stiffness_change", {"duration": 6.0, "outer.damping_mode": "fixed", "safety.enforce": False})
    ev = next(e for e in simulate(config).metrics["events"] if e["kind"] == "stiffness_change")
    assert ev["overshoot_pct"] == pytest.approx(8.33, abs=0.1)


@pytest.mark.slow
def test_on_the_ideal_bench_the_classical_law_tracks_the_sine_as_backstepping_does():
    """Issue 14's last goal: with the static valve and ideal sensors the classical law is within 20 % of the
    paper's backstepping on the 4.4 sine error (measured 0.95x). Its feed-forward is fixed there (gamma_ff 0):
    on a plant its model describes, adapting it only learns the flow disturbance (gamma_ff 1e4: 3.4x)."""
    def max_error(over):
        config, _ = load_scenario("sine", over)
        return simulate(config).metrics["headline"]["max_error_n"]

    paper = max_error({"inner.law": "backstepping"})
    fixed = max_error({"inner.law": "classical"})
    adapted = max_error({"inner.law": "classical", "inner.classical.feedforward_adaptation": 1e4})
    assert fixed <= 1.2 * paper
    assert adapted > 2.0 * fixed
