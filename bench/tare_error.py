"""Where the steady-state error of the true force comes from at R1: the tare's offset error.

Runs constant force (3 s) on the realistic profile over seeds and prints the std of the tare's offset
error, the correlation of the mean true-force error (last 1 s) with it, and the worst steady-state error.
Not a test.   python bench/tare_error.py [--seeds 20]
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.core.metrics import true_force
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario, sensor_profile


def one(seed: int) -> tuple[float, float, float]:
    config, _ = load_scenario("constant_force", {**sensor_profile("realistic"), "plant.seed": seed, "duration": 3.0})
    res = simulate(config)
    s = res.series
    late = s["time"] > 2.0
    bias = float(np.mean(s["force_reference"][late] - true_force(s)[late]))
    return res.metrics["detections"]["force_offset_n"], bias, res.metrics["headline"]["steady_state_error_n"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    args = ap.parse_args()
    with ProcessPoolExecutor() as pool:
        rows = np.array(list(pool.map(one, range(args.seeds))))
    off, bias, sse = rows.T
    print(f"tare offset error: std {off.std():.4f} N, worst {np.abs(off).max():.4f} N ({args.seeds} seeds)")
    print(f"mean true-force error vs tare error: correlation {np.corrcoef(off, bias)[0, 1]:.2f}, "
          f"worst |mean error| {np.abs(bias).max():.4f} N")
    print(f"worst steady-state error (mean |F_r - F_true|, last 1 s): {sse.max():.4f} N")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
