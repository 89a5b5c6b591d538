"""What a running procedure says of itself: its status (/rig/procedure_status) and its summary."""

from __future__ import annotations

from typing import Any

from .compensation import PeakValleyCompensation
from .events import StepRecord
from .measure import MeasuredCycles
from .spec import Procedure
from .waveform import full_cycles


class ProcedureReport:
    """The status and summary of a ProcedureRunner (mixed into it)."""

    procedure: Procedure
    index: int
    tau: float
    state: str
    time: float
    measured: MeasuredCycles
    records: list[StepRecord]
    ended: str | None
    failure_cycle: float | None
    pvc: PeakValleyCompensation | None

    def cycles(self, t: float) -> float:
        raise NotImplementedError

    def status(self) -> dict[str, Any]:
        """The procedure's state now (published on /rig/procedure_status and in the run's summary)."""
        step = self.procedure.steps[self.index]
        ti, full, to = full_cycles(step, self.tau) if self.state != "waiting" else (0, 0, 0)
        return {
            "procedure": self.procedure.name, "state": self.state, "step": self.index + 1,
            "steps": len(self.procedure.steps), "step_name": step.name, "step_kind": step.kind,
            "step_time_s": self.tau, "step_cycles": full, "taper_in_cycles": ti, "taper_out_cycles": to,
            "cycles": self.cycles(self.time), **self.measured.status(),
            "ended": self.ended, "failure_cycle": self.failure_cycle,
            "peak_valley_error_pct": None if self.pvc is None or step.kind != "cycles" else
            self.pvc.errors_pct.get((step.waveform, step.mean, step.amplitude, step.frequency)),
        }

    def summary(self) -> dict[str, Any]:
        """The status and every step's record."""
        return {**self.status(), "source": self.procedure.source,
                "step_records": [r.as_dict() for r in self.records[-200:]],
                "step_records_total": len(self.records)}


