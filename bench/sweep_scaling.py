"""`sweep` on all cores against one core: runs per second, measured side by side in one run.

Eight 2-s constant-force runs (a 4-point grid x 2 seeds), first on 1 worker, then on all cores, then on
1 again (the machine is noisy: the ratio uses the faster of the two single-core passes). Not a test.
    python bench/sweep_scaling.py
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.runs.sweep import points, sweep

RUNS = [{**p, "duration": 2.0} for p in points([("outer.scheduled.bandwidth", [50.0, 100.0, 150.0, 200.0])], 2)]


def rate(jobs: int) -> float:
    t0 = time.perf_counter()
    sweep("constant_force", RUNS, jobs)
    return len(RUNS) / (time.perf_counter() - t0)


def main() -> int:
    cores = os.cpu_count() or 1
    one_a, many, one_b = rate(1), rate(cores), rate(1)
    one = max(one_a, one_b)
    print(f"1 worker: {one:.2f} runs/s (passes {one_a:.2f}, {one_b:.2f}); {cores} workers: {many:.2f} runs/s; "
          f"ratio {many / one:.2f} (goal >= 1.8 on 2 cores)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
