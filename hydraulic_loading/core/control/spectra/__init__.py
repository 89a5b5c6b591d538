"""Load spectra F_r(t): each is a function of time that also counts its completed cycles.

Kinds: constant, steps, ramp, sine (mean, amplitude, frequency, optional cycle count), block
program (ramp / dwell / sine segments with repeat counts, the whole program repeated), and CSV
playback (two columns: time s, force N; linear interpolation, held after the end).
"""

from __future__ import annotations

from pathlib import Path

from ...params import ParameterError, SpectrumParams
from .base import Delayed, LoadSpectrum
from .block import BlockProgram, Segment
from .playback import CsvPlayback
from .simple import Constant, Ramp, Sine, Steps

__all__ = ["BlockProgram", "Constant", "CsvPlayback", "Delayed", "LoadSpectrum", "Ramp", "Segment", "Sine", "Steps",
           "build_spectrum"]


def build_spectrum(p: SpectrumParams, base_dir: Path | None = None) -> LoadSpectrum:
    """The spectrum a ``SpectrumParams`` describes (``Delayed`` by its ``start_time`` when that is > 0)."""
    programme = _build_programme(p, base_dir)
    return Delayed(programme, p.start_time) if p.start_time > 0.0 else programme


def _build_programme(p: SpectrumParams, base_dir: Path | None) -> LoadSpectrum:
    if p.kind == "constant":
        return Constant(p.level)
    if p.kind == "steps":
        return Steps(tuple(float(t) for t in p.step_times), tuple(float(v) for v in p.step_values))
    if p.kind == "ramp":
        return Ramp(p.level, p.ramp_rate, p.ramp_end)
    if p.kind == "sine":
        return Sine(p.level, p.amplitude, p.frequency, p.cycles)
    if p.kind == "block":
        segs = [
            (Segment(k, float(d), float(lv), float(a), float(f)), int(r))
            for k, d, lv, a, f, r in zip(
                p.segment_kinds, p.segment_durations, p.segment_levels,
                p.segment_amplitudes, p.segment_frequencies, p.segment_repeats, strict=False,
            )
        ]
        return BlockProgram(segs, p.program_repeats, initial=p.level)
    if p.kind == "csv":
        path = Path(p.csv_path)
        if not path.is_absolute() and base_dir is not None:
            path = base_dir / path
        return CsvPlayback.from_file(path)
    raise ParameterError("spectrum.kind", f"unknown kind '{p.kind}'")
