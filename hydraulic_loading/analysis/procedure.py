"""A procedure as its bag recorded it: the programme of its metrics and the report's section."""

from __future__ import annotations

from typing import Any

from ..core.control.spectra import LoadSpectrum
from ..tables import fmt


class RecordedProgramme(LoadSpectrum):
    """The programme of a bag whose F_r came from a procedure: it is judged by the procedure's own records, not by
    load events (the procedure file need not be where the bag is analysed)."""

    def __init__(self, start: float) -> None:
        self._start = start

    @property
    def start_time(self) -> float:
        return self._start

    @property
    def stateful(self) -> bool:
        return True

    def bounds(self, duration: float) -> tuple[float, float]:
        return 0.0, 0.0


def procedure_report_lines(p: dict[str, Any] | None) -> list[str]:
    """The report's section on a procedure."""
    if p is None:
        return []
    lines = ["## Procedure", "",
             f"- {p.get('procedure')}: {p.get('ended') or 'not ended (' + str(p.get('state')) + ')'}; step "
             f"{fmt(p.get('step'))} of {fmt(p.get('steps'))} ({p.get('step_name')})",
             f"- {fmt(p.get('cycles'))} programmed full cycles; {fmt(p.get('measured_cycles'))} rainflow cycles of the "
             f"measured force as the procedure counted them ({fmt(p.get('reversals'))} reversals); "
             f"{p.get('cycle_records', 0)} per-cycle peak/valley records on /rig/cycle_records"]
    if p.get("damage") is not None:
        lines.append(f"- Miner damage {p['damage']:.4g} (the procedure's S-N curve)")
    if p.get("stiffness_reference_n_per_m") is not None:
        lines.append(f"- stiffness reference {p['stiffness_reference_n_per_m']:.1f} N/m; the last cycle "
                     f"{fmt(p.get('stiffness_drop_pct'))} % below it")
    if p.get("failure_cycle") is not None:
        lines.append(f"- **specimen failure at cycle {p['failure_cycle']:g}**")
    return [*lines, ""]
