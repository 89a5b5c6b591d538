"""The hydraulic-loading command: JSON shape, tables, one-line errors."""

import json
import subprocess
import sys

import pytest

from hydraulic_loading.cli import main

HEADLINE = {"overshoot_pct", "rise_time_s", "settling_time_s", "steady_state_error_n", "max_error_n",
            "mean_error_n", "std_error_n", "peak_contact_overshoot_n", "impact_velocity_m_s"}


def test_simulate_json_shape(capsys):
    assert main(["simulate", "constant_force", "--duration", "0.3", "--json"]) == 0
    out = capsys.readouterr().out
    doc = json.loads(out)
    assert out.count("\n") == 1
    for key in ("scenario", "damping", "control_period_s", "duration_s", "wall_time_s", "real_time_factor",
                "headline", "events", "estimator", "observer"):
        assert key in doc
    assert set(doc["headline"]) == HEADLINE
    assert doc["scenario"] == "constant_force" and doc["duration_s"] == 0.3
    assert doc["events"][0]["kind"] == "approach"


def test_a_pre_test_zero_runs_the_programme_after_it(capsys):
    assert main(["simulate", "constant_force", "--pre-test-zero", "0.3", "--duration", "0.4", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["duration_s"] == pytest.approx(0.7)  # --duration is the programme's; the zero comes first
    assert doc["events"][0]["kind"] == "approach" and doc["events"][0]["time"] == pytest.approx(0.3)


def test_simulate_table(capsys):
    assert main(["simulate", "sine", "--duration", "0.2", "--damping", "variable"]) == 0
    out = capsys.readouterr().out
    assert "damping variable" in out and "headline metric" in out


@pytest.mark.parametrize("argv, needle", [
    (["simulate", "nope"], "unknown scenario 'nope'"),
    (["simulate", "constant_force", "--control-period=-1e-4"], "control_period"),
    (["simulate", "constant_force", "--control-period", "6e-4"], "stability limit"),
    (["simulate", "constant_force", "--set", "plant.specimen_stiffness=-1.0"], "plant.specimen_stiffness"),
    (["simulate", "constant_force", "--set", "outer.damping_mode=soft"], "outer.damping_mode"),
    (["simulate", "constant_force", "--pre-test-zero", "1", "--set", "spectrum.start_time=0.5"], "not both"),
    (["simulate", "constant_force", "--pre-test-zero=-1"], "finite time >= 0"),
    # a check across parameters names the override that led to it, and what to change
    (["simulate", "sine", "--set", "inner.command_filter_bandwidth=150.0"],
     "with --set inner.command_filter_bandwidth: outer.scheduled.integral_bandwidth: 100 rad/s"),
])
def test_errors_are_one_line(capsys, argv, needle):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and needle in err and "Traceback" not in err


def test_csv_with_non_monotonic_time(tmp_path, capsys):
    spec = tmp_path / "s.csv"
    spec.write_text("0,0\n1,100\n0.5,50\n")
    assert main(["simulate", "constant_force", "--set", "spectrum.kind=csv", "--set", f"spectrum.csv_path={spec}"]) == 2
    assert "does not increase" in capsys.readouterr().err


def test_out_dir_must_be_new(tmp_path, capsys):
    (tmp_path / "x").write_text("")
    assert main(["simulate", "constant_force", "--duration", "0.1", "--out", str(tmp_path)]) == 2
    assert "not empty" in capsys.readouterr().err


def test_module_entry_point_runs_quietly_without_tty():
    proc = subprocess.run([sys.executable, "-m", "hydraulic_loading", "simulate", "stiffness_change",
                           "--duration", "0.2", "--json"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    assert json.loads(proc.stdout)["scenario"] == "stiffness_change"


def test_sweep_runs_the_grid_times_the_seeds(tmp_path, capsys):
    out = tmp_path / "sw"
    assert main(["sweep", "constant_force", "--duration", "0.3", "--grid", "outer.scheduled.bandwidth=50.0,150.0",
                 "--seeds", "2", "--jobs", "2", "--out", str(out), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert len(doc["runs"]) == 4 and (out / "sweep.png").is_file() and (out / "sweep.json").is_file()
    assert {(r["overrides"]["outer.scheduled.bandwidth"], r["overrides"]["plant.seed"]) for r in doc["runs"]} == {
        (50.0, 0), (50.0, 1), (150.0, 0), (150.0, 1)}
    assert main(["sweep", "constant_force", "--grid", "outer.scheduled.bandwidth=50"]) == 2  # an integer for a double
    assert "write 50.0" in capsys.readouterr().err


@pytest.mark.slow
def test_freqresp_measures_the_margins_of_the_valve_aware_loop(tmp_path, capsys):
    """The stepped-sine test of the classical law with a 150 Hz valve (realistic sensors): measured margins
    within the design's reach (model: 16 dB / 69 deg), a Bode PNG and the JSON written."""
    out = tmp_path / "fr"
    assert main(["freqresp", "constant_force", "--sensors", "realistic", "--valve", "realistic", "--loop", "position",
                 "--low", "10.0", "--high", "300.0", "--points", "16", "--jobs", "2", "--out", str(out), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    pos = doc["position"]
    assert doc["position_law"] == "classical"
    assert pos["gain_margin_db"] >= 12.0 and pos["phase_margin_deg"] >= 55.0  # the nominal goals
    assert 20.0 < pos["bandwidth_hz"] < 100.0
    assert (out / "bode.png").stat().st_size > 10_000 and (out / "freqresp.json").is_file()
    assert main(["freqresp", "constant_force", "--high", "3000.0"]) == 2
    assert "Nyquist" in capsys.readouterr().err


@pytest.mark.parametrize("over, code", [
    ([], 0),
    (["--set", "fault.kind=dropout", "--set", "fault.signal=all", "--set", "fault.start=0.2"], 3),  # a safety stop
    (["--set", "safety.velocity_limit=0.1"], 5),  # the approach is faster: a latched hold, to the end
])
def test_the_exit_code_says_how_the_run_ended(over, code, capsys):
    """0 ran to its end, 3 ended early (a safety stop), 5 ran to its end under a latched hold or unload, as the
    realtime commands say it."""
    import json

    got = main(["simulate", "constant_force", "--duration", "0.4", "--json", *over])
    action = json.loads(capsys.readouterr().out.replace("NaN", "null"))["safety_action"]
    assert got == code and action == {0: "none", 3: "stop", 5: "hold"}[code], (action, got)

