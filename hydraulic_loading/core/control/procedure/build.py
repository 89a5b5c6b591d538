"""The programme a ``SpectrumParams`` describes: a load spectrum, or a procedure for kind ``procedure``."""

from __future__ import annotations

from pathlib import Path

from ...params import ParameterError, SpectrumParams
from ..spectra import LoadSpectrum, build_spectrum
from .load import load_procedure
from .runner import ProcedureRunner


def build_programme(p: SpectrumParams, base_dir: Path | None = None) -> LoadSpectrum:
    """``build_spectrum``, and for ``kind: procedure`` a fresh ``ProcedureRunner`` of ``p.procedure`` (its own
    clock starts at ``p.start_time``, after a pre-test zero)."""
    if p.kind != "procedure":
        return build_spectrum(p, base_dir)
    if not p.procedure:
        raise ParameterError("spectrum.procedure", "kind 'procedure' needs a procedure file (--procedure FILE)")
    path = Path(p.procedure)
    if not path.is_absolute() and base_dir is not None:
        path = base_dir / path
    return ProcedureRunner(load_procedure(path), p.start_time)
