"""Terminal progress: shown on a TTY (stderr), silent under --json or without a TTY."""

from __future__ import annotations

import sys
import time
from typing import Any


class Progress:
    """``update(done, total, unit)`` redraws one status line at most 10 times a second."""

    def __init__(self, label: str, enabled: bool | None = None) -> None:
        self.label = label
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self._last = 0.0
        self._shown = False

    def update(self, done: float, total: float, unit: str = "s") -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self._last < 0.1 and done < total:
            return
        self._last = now
        fmt = f"{done:.1f}/{total:.1f} {unit}" if unit == "s" else f"{done:g}/{total:g} {unit}"
        sys.stderr.write(f"\r{self.label}: {fmt}   ")
        sys.stderr.flush()
        self._shown = True

    def close(self) -> None:
        if self.enabled and self._shown:
            sys.stderr.write("\r" + " " * 60 + "\r")
            sys.stderr.flush()


def pool_map(fn: Any, jobs: list[Any], label: str, workers: int | None = None, enabled: bool | None = None,
             unit: str = "runs") -> list[Any]:
    """``fn`` over ``jobs`` on a process pool (in order), with one progress line while it runs."""
    from concurrent.futures import ProcessPoolExecutor

    bar = Progress(label, enabled)
    out: list[Any] = []
    with ProcessPoolExecutor(max_workers=workers) as pool:
        for i, r in enumerate(pool.map(fn, jobs), start=1):
            out.append(r)
            bar.update(i, len(jobs), unit)
    bar.close()
    return out
