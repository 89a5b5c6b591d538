"""The run manifest every bag carries (scenario, parameters, version, git revision, seed, pacing, host)."""

from __future__ import annotations

import math
import platform
import socket
import subprocess
import time
from pathlib import Path
from typing import Any

from .. import __version__

ROOT = Path(__file__).resolve().parents[2]


def git_revision() -> str | None:
    try:
        out = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return out.stdout.strip() or None if out.returncode == 0 else None


def jsonable(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    return value


def build_manifest(scenario: str, source: str, pacing: str, seed: int, parameters: dict[str, dict[str, Any]],
                   extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """``parameters``: node name -> {parameter: value} as each node had them at start."""
    return {
        "scenario": scenario,
        "source": source,
        "pacing": pacing,
        "seed": seed,
        "package": "hydraulic_loading",
        "version": __version__,
        "git_revision": git_revision(),
        "host": socket.gethostname(),
        "platform": platform.platform(),
        "created_unix_s": time.time(),
        "parameters": {node: {k: jsonable(v) for k, v in sorted(p.items())} for node, p in parameters.items()},
        **(extra or {}),
    }
