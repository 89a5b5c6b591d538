"""Writing a procedure's checkpoint while a run goes: atomically (a torn write leaves the last good one), at every
change of step or state and at least once a minute of the programme's time."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

from ..core.control.procedure import ProcedureRunner
from ..core.control.procedure.checkpoint import checkpoint, procedure_digest

CHECKPOINT_NAME = "checkpoint.json"
EVERY_S = 60.0


def write_atomically(path: Path, data: dict[str, Any]) -> None:
    """``path`` holds the old content or the new, never a torn file (a temporary beside it, fsync, rename)."""
    tmp = path.with_name(f".{path.name}.tmp")
    with tmp.open("w") as fh:
        json.dump(data, fh)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


class CheckpointWriter:
    """``update(t)`` once a sample: writes ``path`` when the procedure's status log grew or EVERY_S passed."""

    def __init__(self, path: Path, runner: ProcedureRunner, tare: Any) -> None:
        self.path, self.runner, self.tare = path, runner, tare
        self.digest = procedure_digest(runner.procedure.source)  # the file is read once, not at every write
        self._logged = 0
        self._at = -math.inf
        self.writes = 0

    def update(self, t: float, force: bool = False) -> None:
        r = self.runner
        if not force and len(r.status_log) == self._logged and t - self._at < EVERY_S:
            return
        self._logged, self._at = len(r.status_log), t
        tare = self.tare
        write_atomically(self.path, checkpoint(r, (tare.offset, tare.sigma, tare.n), self.digest))
        self.writes += 1


def read_checkpoint(directory: Path) -> dict[str, Any]:
    """The checkpoint a run with ``--out directory`` left."""
    path = directory / CHECKPOINT_NAME if directory.is_dir() else directory
    if not path.is_file():
        raise FileNotFoundError(f"no checkpoint at '{path}': --resume takes the --out directory of a procedure's run")
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise ValueError(f"checkpoint '{path}' is not valid JSON ({exc.msg})") from None
