"""Write an offline run to disk (series + metrics); replaced by the bag writer once it exists."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np


def write_run(result, out: Path) -> Path:
    """Write ``series.npz`` and ``metrics.json`` of ``result`` into the new directory ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(out / "series.npz", **result.series)
    (out / "metrics.json").write_text(json.dumps(result.summary(), indent=1))
    return out
