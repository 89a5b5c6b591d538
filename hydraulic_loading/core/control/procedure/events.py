"""What a procedure keeps and says: a record per step, and its status as /rig/procedure_status carries it."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass
class StepRecord:
    """One step as it ran: when it started and ended, why it ended, its cycles (programmed and measured)."""

    step: int
    name: str
    kind: str
    start_time: float
    end_time: float | None = None
    end: str | None = None
    taper_in_cycles: int = 0
    cycles: int = 0
    taper_out_cycles: int = 0
    measured_cycles: float = 0.0
    events: list[tuple[float, str]] = field(default_factory=list)

    def close(self, t: float, reason: str, taper_in: int, cycles: int, taper_out: int, measured: float) -> None:
        self.end_time, self.end = t, reason
        self.taper_in_cycles, self.cycles, self.taper_out_cycles, self.measured_cycles = taper_in, cycles, taper_out, \
            measured

    def as_dict(self) -> dict[str, Any]:
        return {"step": self.step, "name": self.name, "kind": self.kind, "start_time_s": self.start_time,
                "end_time_s": self.end_time, "end": self.end, "taper_in_cycles": self.taper_in_cycles,
                "cycles": self.cycles, "taper_out_cycles": self.taper_out_cycles,
                "measured_cycles": self.measured_cycles, "events": [list(e) for e in self.events]}



def status_fields(status: dict[str, Any]) -> tuple[int, str, list[tuple[str, str]]]:
    """(level 0 OK / 1 WARN / 2 ERROR, message, key-value pairs) of a status: /rig/procedure_status's fields."""
    state = status["state"]
    level = 0 if state in ("running", "returning", "waiting") else 1
    if status.get("failure_cycle") is not None:
        level = 2
    message = status["ended"] or f"step {status['step']}/{status['steps']} {status['step_name']}: {state}"
    values = [(k, "" if v is None else f"{v:.12g}" if isinstance(v, float) else str(v)) for k, v in status.items()]
    return level, message, values


INTEGERS = ("step", "steps", "step_cycles", "taper_in_cycles", "taper_out_cycles", "reversals")
NUMBERS = ("step_time_s", "cycles", "measured_cycles", "damage", "stiffness_reference_n_per_m", "stiffness_drop_pct",
           "failure_cycle", "peak_valley_error_pct")


def status_from_fields(values: list[tuple[str, str]]) -> dict[str, Any]:
    """A status back from /rig/procedure_status's key-value pairs (numbers as numbers, '' as None)."""
    out: dict[str, Any] = {}
    for key, text in values:
        out[key] = None if text == "" else int(text) if key in INTEGERS else float(text) if key in NUMBERS else text
    return out
