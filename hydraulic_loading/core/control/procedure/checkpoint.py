"""A running procedure's state as plain data, and a runner restored from it: what a test resumes from after an
interlock reset or a killed process (the programme position, the cycle counters, what was measured, the stiffness
reference, the load cell's tare)."""

from __future__ import annotations

import hashlib
from dataclasses import asdict
from pathlib import Path
from typing import Any

from .events import StepRecord
from .runner import ProcedureRunner
from .state import State

VERSION = 1


def procedure_digest(path: str | Path) -> str:
    """The procedure file's SHA-256: a checkpoint resumes only the procedure it was taken of."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def checkpoint(runner: ProcedureRunner, tare: tuple[float, float, int] | None = None,
               digest: str | None = None) -> dict[str, Any]:
    """Everything ``restore`` needs, JSON-serialisable; ``tare`` = (offset N, sigma N, readings); ``digest`` the
    procedure file's (read from it when not given)."""
    m = runner.measured
    rf = m.rainflow
    return {
        "version": VERSION, "procedure": runner.procedure.name,
        "digest": digest if digest is not None else procedure_digest(runner.procedure.source),
        "time": runner.time, "state": runner.state, "index": runner.index, "tau": runner.tau,
        "step_start": runner._step_start, "fired": sorted(runner._fired), "cycles_done": runner.cycles_done,
        "last_full": runner._last_full, "ended": runner.ended, "failure_cycle": runner.failure_cycle,
        "measured": {"reversals": m.reversals, "step_reversals": m.step_reversals, "seen": m.seen,
                     "ref_sum": m._ref_sum, "ref_n": m._ref_n, "reference": m.reference, "last_mean": m.last_mean,
                     "gate": None if m.detector is None else m.detector.hysteresis,
                     "closed_cycles": rf.closed_cycles, "closed_damage": rf.closed_damage, "residue": rf.residue},
        "records": [asdict(r) for r in runner.records[-200:]], "records_total": len(runner.records),
        "tare": None if tare is None else list(tare),
    }


def restore(runner: ProcedureRunner, state: dict[str, Any]) -> None:
    """Continue ``runner`` (fresh, of the same procedure) from ``state``: at its first programme sample F_r returns
    from where the law has it to the programme at the saved time, and the clock runs on from there."""
    if state.get("version") != VERSION:
        raise ValueError(f"checkpoint version {state.get('version')!r} is not {VERSION}")
    if state["digest"] != procedure_digest(runner.procedure.source):
        raise ValueError(f"the checkpoint is of another procedure file ({state['procedure']!r}, a different "
                         f"digest): resume with the file the test ran")
    if state["state"] == State.ENDED:
        raise ValueError(f"the test had ended ({state['ended']}): nothing to resume")
    runner.index, runner.tau, runner._step_start = int(state["index"]), float(state["tau"]), float(state["step_start"])
    runner._fired = set(state["fired"])
    runner.cycles_done, runner._last_full = int(state["cycles_done"]), int(state["last_full"])
    m, saved = runner.measured, state["measured"]
    m.reversals, m.step_reversals, m.seen = int(saved["reversals"]), int(saved["step_reversals"]), int(saved["seen"])
    m._ref_sum, m._ref_n, m.reference, m.last_mean = saved["ref_sum"], saved["ref_n"], saved["reference"], \
        saved["last_mean"]
    m.rainflow.closed_cycles, m.rainflow.closed_damage = saved["closed_cycles"], saved["closed_damage"]
    m.rainflow._residue = [float(v) for v in saved["residue"]]
    runner.records = [StepRecord(**{**r, "events": [tuple(e) for e in r["events"]]}) for r in state["records"]]
    runner.records[-1].events.append((0.0, f"resumed from the checkpoint at t = {state['time']:.4f} s"))
    runner.resume_from = state
