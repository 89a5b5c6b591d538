"""The loop on the realistic bench (issue 10): every law holds, the tare removes an offset, noise costs
accuracy monotonically, and nothing false is detected. Metrics are on the true force."""

from concurrent.futures import ProcessPoolExecutor

import pytest

from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario, rig_profile


def _run(case: str, profile: str, **over):
    config, _ = load_scenario(case, {**rig_profile(profile), **over})
    return simulate(config)


def _summary(job):
    case, profile, over = job
    r = _run(case, profile, **over)
    return r.metrics, r.extra["trips"]


@pytest.mark.slow
def test_default_law_on_r1_constant_force():
    """10 s of 1000 N with R1 sensors: no trip (the health monitor included), no false contact, and the
    true force within 0.1 % overshoot and 0.1 N of the reference (R1 noise is 1 N)."""
    r = _run("constant_force", "realistic", **{"plant.seed": 11})
    m = r.metrics
    assert r.extra["trips"] == []
    assert m["detections"]["false_contact_samples"] == 0 and m["detections"]["estimator_resets"] == 0
    assert m["headline"]["overshoot_pct"] <= 0.1 and m["headline"]["settling_time_s"] <= 0.2
    assert m["headline"]["steady_state_error_n"] <= 0.1
    assert m["headline_measured"]["steady_state_error_n"] > m["headline"]["steady_state_error_n"]  # noise
    assert m["detections"]["force_noise_n"] == pytest.approx(1.0, rel=0.2)  # the tare measured sigma_F


@pytest.mark.slow
@pytest.mark.parametrize("offset", [-20.0, 20.0])
def test_tare_removes_a_load_cell_offset(offset):
    base = _run("constant_force", "realistic", **{"plant.seed": 4, "duration": 2.0})
    shifted = _run("constant_force", "realistic", **{"plant.seed": 4, "duration": 2.0, "sensors.force_offset": offset})
    assert shifted.extra["trips"] == []
    assert shifted.metrics["detections"]["force_offset_n"] == pytest.approx(offset, abs=0.3)
    for key in ("overshoot_pct", "steady_state_error_n", "settling_time_s"):
        a, b = base.metrics["headline"][key], shifted.metrics["headline"][key]
        assert b == pytest.approx(a, abs=0.05 if key != "overshoot_pct" else 0.02), key


@pytest.mark.slow
def test_more_noise_costs_accuracy_and_detects_nothing_false():
    jobs = [("sine", p, {"plant.seed": 2, "duration": 6.0}) for p in ("ideal", "r0.5", "realistic", "r2")]
    with ProcessPoolExecutor(2) as pool:
        results = list(pool.map(_summary, jobs))
    errors = [m["headline"]["std_error_n"] for m, _ in results]
    assert errors == sorted(errors), errors  # monotonic in the sensor noise
    for m, trips in results:
        assert trips == [] and m["detections"]["false_contact_samples"] == 0
        assert m["headline"]["max_error_n"] <= 1.0  # the true force tracks the sine within 1 N at R2


@pytest.mark.parametrize("law", ["fixed", "variable"])
def test_paper_laws_with_their_documented_fixes_on_r1(law):
    """The paper's laws (protected, noise-aware switch) at R1: no trip, and steady state within noise."""
    r = _run("constant_force", "realistic", **{"plant.seed": 5, "outer.damping_mode": law, "duration": 3.0})
    assert r.extra["trips"] == []
    assert r.metrics["contact"]["peak_contact_overshoot_n"] <= 20.0  # 2 % of 1000 N
    assert r.metrics["detections"]["false_contact_samples"] == 0


def _fundamental_of_true_error(r, since: float) -> float:
    """Amplitude of the 1 Hz component of F_r - F_true from ``since`` on (the sine programme's fundamental)."""
    import numpy as np

    from hydraulic_loading.core.analysis.metrics import true_force

    s = r.series
    keep = s["time"] >= since
    e, t = (s["force_reference"] - true_force(s))[keep], s["time"][keep]
    return float(np.hypot(2 * np.mean(e * np.cos(2 * np.pi * t)), 2 * np.mean(e * np.sin(2 * np.pi * t))))


@pytest.mark.slow
def test_cyclic_compensation_removes_the_sine_s_periodic_error():
    """4.4 for 4 s: the cyclic compensation (core.control.force.harmonic) takes the 1 Hz error of the true force in the 4th
    second from 0.012 N to < 10 % of that on the ideal bench; at R1 (3 seeds) it at least halves it (what is
    left there is the coefficients' own noise, sigma_F sqrt(gamma dt / 2) = 0.02 N each)."""
    def fundamental(profile: str, gain: float, seed: int) -> float:
        return _fundamental_of_true_error(
            _run("sine", profile, **{"duration": 4.0, "outer.harmonic.gain": gain, "plant.seed": seed}), 3.0)

    off, on = fundamental("ideal", 0.0, 0), fundamental("ideal", 5.0, 0)
    assert off > 0.005 and on < 0.1 * off
    jobs = [(g, s) for g in (0.0, 5.0) for s in range(3)]
    with ProcessPoolExecutor(2) as pool:
        values = list(pool.map(_fundamental_r1, jobs))
    assert sum(values[3:]) < 0.5 * sum(values[:3])


def _fundamental_r1(job):
    gain, seed = job
    return _fundamental_of_true_error(
        _run("sine", "realistic", **{"duration": 4.0, "outer.harmonic.gain": gain, "plant.seed": seed}), 3.0)


def _band_rms_of_true_error(job) -> float:
    """RMS of F_r - F_true between 1.5 and 5 Hz from t = 1 s on (constant force, R1, static valve)."""
    from hydraulic_loading.core.analysis.metrics import band_rms, true_force

    bandwidth, seed = job
    s = _run("constant_force", "realistic", **{"duration": 5.0, "plant.seed": seed,
                                               "outer.scheduled.bandwidth": bandwidth,
                                               "outer.hold.bandwidth_scale": 1.0}).series  # no static hold's slowing
    keep = s["time"] >= 1.0
    e = (s["force_reference"] - true_force(s))[keep]
    return band_rms(e, float(s["time"][1] - s["time"][0]), [(1.5, 5.0)])[0]


@pytest.mark.slow
def test_the_impedance_passes_load_cell_noise_in_its_bandwidth():
    """In contact the impedance e answers only the force the model K_m_hat (x_p - x_e_hat) does not explain, i.e.
    the load cell's noise: at R1 (sigma_F 1 N, bandwidth scale 0.1) the profile's 30 rad/s (3 rad/s) passes
    far less of it between 1.5 and 5 Hz than 150 rad/s (15 rad/s) did (measured 4x over 6 seeds; a first-order
    loop would give (15/3)^(1/2) ~ 2.2x at least), 2 seeds. With the profile's static hold off (it slows both to a
    tenth, below the band, test_a_static_programme_averages_the_load_cell_and_a_sine_keeps_its_bandwidths)."""
    jobs = [(b, s) for b in (150.0, 30.0) for s in (0, 1)]
    with ProcessPoolExecutor(2) as pool:
        wide_0, wide_1, narrow_0, narrow_1 = pool.map(_band_rms_of_true_error, jobs)
    assert narrow_0 + narrow_1 < 0.5 * (wide_0 + wide_1), (wide_0, wide_1, narrow_0, narrow_1)


@pytest.mark.slow
def test_a_pre_test_zero_measures_the_offset_the_approach_cannot():
    """spectrum.start_time 2 s at R1 with a +20 N load-cell offset: the tare averages the 10 000 readings of the
    hold, so its offset error is within 5 sigma_F / sqrt(10 000) = 0.05 N (the approach's ~650 free-space samples
    alone give sigma_F / sqrt(650) = 0.04 N std); the piston holds still meanwhile, and the 4.1 metrics are taken
    from the programme's start."""
    import numpy as np

    r = _run("constant_force", "realistic", **{"plant.seed": 6, "duration": 4.0, "spectrum.start_time": 2.0,
                                               "sensors.force_offset": 20.0})
    m, s = r.metrics, r.series
    assert r.extra["trips"] == []
    assert m["detections"]["force_offset_n"] == pytest.approx(20.0, abs=0.05)
    hold = s["time"] < 2.0
    assert np.ptp(s["position"][hold]) < 1e-4 and np.all(s["force_reference"][hold] == 0.0)
    assert m["events"][0]["kind"] == "approach" and m["events"][0]["time"] == 2.0
    assert m["headline"]["settling_time_s"] <= 0.2 and m["headline"]["overshoot_pct"] <= 0.1


@pytest.mark.parametrize("seed", [54, 171, 178, 193])
def test_no_false_contact_in_the_first_samples(seed):
    """R1 seeds whose first load-cell readings are equal after quantisation (sigma_F 0 from them) and then run above
    1 N: they used to declare contact within 5 samples and freeze the tare with that sigma_F for the whole run
    (seed 54 + 150 Hz valve + 1 s zero then tripped a stiffness drop at the first contact). Now the free space is
    free of contact until the specimen is reached, and the run loads normally."""
    import numpy as np


    r = _run("constant_force", "realistic", **rig_profile(valve="realistic"), **{"plant.seed": seed, "duration": 0.4})
    s = r.series
    free = s["position"] < s["contact_position_true"]
    assert not np.any(s["in_contact"].astype(bool) & free)
    assert not r.extra["trips"]
    assert s["in_contact"][-1]


@pytest.mark.slow
def test_a_static_programme_averages_the_load_cell_and_a_sine_keeps_its_bandwidths():
    """R1 + the 150 Hz valve, 1 s zero. A sine never holds: its run is the same to the digit with the static
    programme's slower loops off (outer.hold.bandwidth_scale 1, no tracking integral). A constant load follows the
    load cell's noise less in its hold: over the last 2 s the slow part of the true force's error (its 0.5 s moving
    mean, std) falls: over 3 seeds to less than 0.6 of its value without the hold (the loops at a tenth of their
    bandwidths pass about sqrt(0.1) = 0.32 of the noise; measured 0.33)."""
    import numpy as np

    from hydraulic_loading.core.analysis.metrics import true_force
    from hydraulic_loading.scenarios import pre_test_zero

    off = {"outer.hold.bandwidth_scale": 1.0, "outer.hold.tracking_bandwidth": 0.0}

    def series(case, seed, **over):
        base = {**rig_profile("realistic", "realistic"), "plant.seed": seed, **over}
        config, _ = load_scenario(case, pre_test_zero(case, base, 1.0))
        return simulate(config).series

    a, b = series("sine", 2, duration=3.0), series("sine", 2, duration=3.0, **off)
    assert np.array_equal(a["valve_voltage"], b["valve_voltage"])
    slow = {}
    for name, over in (("hold", {}), ("no hold", off)):
        for seed in (0, 1, 2):
            s = series("constant_force", seed, duration=4.0, **over)
            e = (s["force_reference"] - true_force(s))[s["time"] >= s["time"][-1] - 2.0]
            slow.setdefault(name, []).append(np.convolve(e, np.ones(2500) / 2500, mode="valid").std())
    assert np.mean(slow["hold"]) < 0.6 * np.mean(slow["no hold"]), slow
