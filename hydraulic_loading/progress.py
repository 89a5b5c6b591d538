"""Terminal progress: shown on a TTY (stderr), silent under --json or without a TTY."""

from __future__ import annotations

import sys
import time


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
