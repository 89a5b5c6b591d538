"""`hydraulic-loading sweep`: N offline runs over a parameter grid and / or seeds on a process pool.

Each run is one point of the Cartesian product of the ``--grid NAME=V1,V2,...`` axes (values typed as rcl
types them) times ``--seeds`` (``plant.seed`` 0..N-1); the table and the JSON hold one row per run with
the headline metrics on the true force and the false detections; the plot shows each swept metric
against the first grid axis, worst over seeds.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from ..paramtypes import value_of

METRICS = ("overshoot_pct", "settling_time_s", "steady_state_error_n", "max_error_n", "mean_error_n",
           "std_error_n", "peak_contact_overshoot_n")


class SweepError(ValueError):
    """A malformed --grid axis."""


def parse_axis(text: str) -> tuple[str, list[Any]]:
    """``NAME=V1,V2,...`` -> (NAME, typed values); a value list in brackets stays one value."""
    name, sep, values = text.partition("=")
    if not sep or not name or not values:
        raise SweepError(f"--grid expects NAME=V1,V2,..., got '{text}'")
    return name, [value_of(v.strip(), f"--grid {name}") for v in values.split(",")]


def points(axes: list[tuple[str, list[Any]]], seeds: int) -> list[dict[str, Any]]:
    """Every run's overrides: the grid's product times the seeds."""
    names = [n for n, _ in axes]
    out = []
    for combo in itertools.product(*(v for _, v in axes)):
        for seed in range(seeds):
            out.append({**dict(zip(names, combo, strict=True)), "plant.seed": seed})
    return out


def _run(job: tuple[str, dict[str, Any]]) -> dict[str, Any]:
    from ..scenarios import load_scenario
    from .offline import simulate

    scenario, over = job
    config, _ = load_scenario(scenario, over)
    res = simulate(config)
    m = res.metrics
    return {"overrides": over, **{k: m["headline"].get(k) for k in METRICS},
            "false_contact_samples": m["detections"]["false_contact_samples"],
            "trips": [t["source"] for t in res.extra["trips"]], "wall_time_s": res.wall_time_s}


def sweep(scenario: str, runs: list[dict[str, Any]], jobs: int | None = None,
          progress: Callable[[float, float, str], None] | None = None) -> list[dict[str, Any]]:
    """Run every point (validated first, so a bad value fails before any run) on ``jobs`` processes."""
    from ..scenarios import load_scenario

    for over in runs[:1] + runs[-1:]:
        load_scenario(scenario, over)
    workers = max(1, min(jobs or os.cpu_count() or 1, len(runs)))
    rows: list[dict[str, Any]] = []
    with ProcessPoolExecutor(max_workers=workers) as pool:
        for i, row in enumerate(pool.map(_run, [(scenario, o) for o in runs]), start=1):
            rows.append(row)
            if progress:
                progress(i, len(runs), "runs")
    return rows


def plot(rows: list[dict[str, Any]], axis: str, path: Path) -> Path:
    """The swept metrics against ``axis``, worst over the other axes and seeds."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    xs = sorted({r["overrides"][axis] for r in rows}, key=lambda v: (isinstance(v, str), v))
    shown = [m for m in METRICS if any(r[m] is not None for r in rows)]
    fig, axes = plt.subplots(1, len(shown), figsize=(3.2 * len(shown), 3.0), squeeze=False)
    for ax, metric in zip(axes[0], shown, strict=True):
        worst = [max((abs(r[metric]) for r in rows if r["overrides"][axis] == x and r[metric] is not None),
                     default=float("nan")) for x in xs]
        ax.plot([str(x) for x in xs], worst, marker="o")
        ax.set_title(metric, fontsize=9)
        ax.set_xlabel(axis, fontsize=8)
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
