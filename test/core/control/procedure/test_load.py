"""Procedure files: what loads, and one-line errors that name the file, the entry and what is allowed."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from hydraulic_loading.core.control.procedure import ProcedureError, load_procedure

ROOT = Path(__file__).resolve().parents[4]


def _write(tmp_path: Path, text: str, name: str = "p.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_block_repeats_its_steps_and_the_bounds_cover_every_level(tmp_path):
    p = load_procedure(_write(tmp_path, """
name: two levels
steps:
  - {ramp: {level: 600, duration: 0.5}}
  - block:
      repeat: 3
      steps:
        - {name: low, cycles: {mean: 600, amplitude: 200, frequency: 10, count: 100}}
        - {name: high, cycles: {mean: 600, amplitude: 400, frequency: 10, count: 50}}
  - {dwell: {level: 0, duration: 1}}
"""))
    assert [s.name for s in p.steps] == ["ramp 1", *(["low", "high"] * 3), "dwell 3"]
    assert p.bounds() == (0.0, 1000.0)
    assert p.max_duration == 3600.0 and p.sn_curve is None


@pytest.mark.parametrize(("text", "where", "why"), [
    ("steps: []", "steps", "non-empty list"),
    ("steps: [{cycles: {mean: 0, amplitude: 1, frequency: -1}}]", "steps[0].cycles.frequency", "must be > 0"),
    ("steps: [{cycles: {waveform: square}}]", "steps[0].cycles.waveform", "one of sine, triangle, haversine"),
    ("steps: [{ramp: {level: 1, duration: 1, speed: 3}}]", "steps[0].ramp", "unknown key 'speed'"),
    ("steps: [{ramp: {duration: 1}}]", "steps[0].ramp", "needs its end 'level'"),
    ("steps: [{dwell: {duration: 1}, end: [{cycles: 3, action: explode}]}]", "steps[0].end[0].action",
     "one of next, hold, unload, stop"),
    ("steps: [{dwell: {duration: 1}, end: [{damage: 0.5}]}]", "end", "needs the procedure's sn_curve"),
    ("steps: [{playout: {csv: missing.csv}}]", "steps[0].playout.csv", "no such file"),
    ("steps: [{cycles: {mean: 500, amplitude: 100}}]", "step 1 (cycles 1)", "put a ramp to 500 N before it"),
    ("steps: [{ramp: {level: 2e7, duration: 1}}]", "steps[0].ramp.level", "in [-1e+07, 1e+07]"),
    ("parameters: {spectrum.level: 3}\nsteps: [{dwell: {duration: 1}}]", "parameters", "spectrum.* cannot"),
    ("steps: [{dwell: {duration: 1}, ramp: {level: 1, duration: 1}}]", "steps[0]", "exactly one of"),
    ("steps: [{dwell: {duration: 1}]", "line 1", "not valid YAML"),
])
def test_errors_are_one_line_naming_the_entry(tmp_path, text, where, why):
    path = _write(tmp_path, text)
    with pytest.raises(ProcedureError) as info:
        load_procedure(path)
    message = str(info.value)
    assert "\n" not in message and f"{path}: {where}: " in message and why in message


def test_a_playout_reads_its_csv_beside_the_procedure(tmp_path):
    (tmp_path / "h.csv").write_text("time,force\n0,0\n1,300\n2,100\n")
    p = load_procedure(_write(tmp_path, "steps: [{playout: {csv: h.csv, repeat: 2}}]"))
    assert p.steps[0].history is not None and p.steps[0].repeat == 2 and p.bounds() == (0.0, 300.0)


def test_the_shipped_procedures_load():
    files = sorted((ROOT / "config" / "procedures").glob("*.yaml"))
    assert files
    for path in files:
        p = load_procedure(path)
        assert p.steps and all(math.isfinite(v) for v in p.bounds())
