"""Load spectra: values, cycle counts, validation."""

import math

import pytest

from hydraulic_loading.core.control.spectra import BlockProgram, CsvPlayback, Segment, Sine, Steps, build_spectrum
from hydraulic_loading.core.params import ParameterError, SpectrumParams, coerce


def test_steps_and_events():
    s = build_spectrum(SpectrumParams(kind="steps", step_times=(0.0, 2.5, 5.0), step_values=(500.0, 1000.0, 1500.0)))
    assert [s.value(t) for t in (0.0, 2.49, 2.5, 7.0)] == [500.0, 500.0, 1000.0, 1500.0]
    assert s.event_times(10.0) == [2.5, 5.0]
    assert isinstance(s, Steps)


def test_sine_value_and_cycle_limit():
    s = Sine(1000.0, 500.0, 1.0, cycle_limit=3)
    assert s.value(0.25) == pytest.approx(1500.0)
    assert s.cycles(2.5) == 2 and s.cycles(10.0) == 3
    assert s.value(3.25) == 1000.0


def test_ramp_holds_after_end():
    s = build_spectrum(SpectrumParams(kind="ramp", level=100.0, ramp_rate=50.0, ramp_end=2.0))
    assert s.value(1.0) == 150.0 and s.value(5.0) == 200.0


def test_block_program_repeats_and_counts_cycles():
    prog = BlockProgram(
        [(Segment("ramp", 1.0, 1000.0), 1), (Segment("sine", 2.0, 1000.0, 200.0, 2.0), 2), (Segment("dwell", 1.0, 500.0), 1)],
        program_repeats=2,
    )
    assert prog.total_duration == 12.0
    assert prog.value(0.5) == pytest.approx(500.0)
    assert prog.value(1.125) == pytest.approx(1200.0)
    assert prog.value(5.5) == 500.0
    assert prog.cycles(5.0) == 8 and prog.cycles(12.0) == 16
    assert prog.event_times(20.0) == [5.0, 11.0]


def test_csv_playback_interpolates(tmp_path):
    f = tmp_path / "spec.csv"
    f.write_text("time_s,force_n\n0,0\n1,100\n2,50\n")
    s = CsvPlayback.from_file(f)
    assert s.value(0.5) == 50.0 and s.value(1.5) == 75.0 and s.value(9.0) == 50.0


@pytest.mark.parametrize("text, message", [
    ("0,0\n1,10\n1,20\n", "does not increase"),
    ("0,0\nx,y\n", "expected 'time,force'"),
    ("0,0\n", "at least two rows"),
    ("0,0\n1,nan\n", "non-finite"),
])
def test_csv_validation(tmp_path, text, message):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(ParameterError, match=message):
        CsvPlayback.from_file(f)


def test_spectrum_params_cross_checks():
    with pytest.raises(ParameterError, match="one value per entry"):
        coerce(SpectrumParams(), {"kind": "steps", "step_times": [0.0, 1.0], "step_values": [1.0]})
    with pytest.raises(ParameterError, match="increase strictly"):
        coerce(SpectrumParams(), {"kind": "steps", "step_times": [1.0, 0.0], "step_values": [1.0, 2.0]})
    with pytest.raises(ParameterError, match="not one of"):
        coerce(SpectrumParams(), {"kind": "square"})
    assert math.isinf(SpectrumParams().ramp_end)


def test_a_delayed_programme_starts_at_its_start_time():
    """spectrum.start_time (a pre-test zero): F_r = 0 before it, then the programme on its own clock."""
    base = build_spectrum(coerce(SpectrumParams(), {"kind": "steps", "step_times": (0.0, 1.0),
                                                  "step_values": (500.0, 800.0)}))
    late = build_spectrum(coerce(SpectrumParams(), {"kind": "steps", "step_times": (0.0, 1.0),
                                                  "step_values": (500.0, 800.0), "start_time": 2.0}))
    assert base.start_time == 0.0 and late.start_time == 2.0
    assert late.value(1.999) == 0.0 and late.derivatives(1.0) == (0.0, 0.0, 0.0, 0.0)
    for t in (2.0, 2.5, 3.0, 4.0):
        assert late.value(t) == base.value(t - 2.0)
    assert late.event_times(10.0) == [2.0 + e for e in base.event_times(8.0)] == [3.0]
    sine = build_spectrum(coerce(SpectrumParams(), {"kind": "sine", "amplitude": 100.0, "start_time": 1.5}))
    assert sine.cyclic(1.0) is None and sine.cyclic(1.75)[1] == pytest.approx(2.0 * math.pi * 0.25)
