"""Test procedures: steps with end conditions and actions, a programme clock that pauses, cycles counted from the
measured force (docs/procedures.md)."""

from .build import build_programme
from .events import status_fields, status_from_fields
from .load import ProcedureError, load_procedure
from .runner import ProcedureRunner
from .spec import ACTIONS, CONDITIONS, STEP_KINDS, WAVEFORMS, EndCondition, Procedure, Step
from .state import ProcedureSignals, State

__all__ = ["ACTIONS", "CONDITIONS", "STEP_KINDS", "WAVEFORMS", "EndCondition", "Procedure", "ProcedureError",
           "ProcedureRunner", "ProcedureSignals", "State", "Step", "build_programme", "load_procedure",
           "status_fields", "status_from_fields"]
