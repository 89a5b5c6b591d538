"""Where the steady-state error of the true force comes from at R1: the tare, the loop's own noise, the disturbance.

Constant force on the realistic profile over seeds. Each row is worst / spread over the seeds of: the tare's
offset error, the mean true-force error over the last 1 s (|bias|), and the steady-state error (mean |F_r - F_true|
over the last 1 s, the headline metric), and the best offset error any tare could have: the mean of the load cell's
noise (F_1 - F_true) over every sample before the true first contact, which for white Gaussian noise is the
minimum-variance unbiased estimate of the offset from the free-space samples. Rows:

- the default run (the tare averages the free-space samples from t = 0 until contact, ~0.1 s);
- a longer tare: the programme holds F_r = 0 for T0 s before the 1000 N step (the tare averages all of it; the
  scheduled law meanwhile moves to x_e_hat(0), so these rows say nothing about settling);
- a 4 s tare with the noise-scheduled loop slowed further (``outer.scheduled.noise_reference``, 0.1 N in the profile): less
  load-cell noise reaches the true force, but less of the 0.1 Hz disturbance flow (eq. 40) is rejected.

Not a test.   python bench/tare_error.py [--seeds 20] [--valve realistic]
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.core.analysis.metrics import true_force
from hydraulic_loading.progress import Progress
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario, rig_profile

ROWS: list[tuple[str, float, dict[str, Any]]] = [
    ("default (tare until contact)", 0.0, {}),
    ("tare 1 s before the programme", 1.0, {}),
    ("tare 4 s before the programme", 4.0, {}),
    ("tare 4 s, noise_reference 0.05 N", 4.0, {"outer.scheduled.noise_reference": 0.05}),
    ("tare 4 s, noise_reference 0.03 N", 4.0, {"outer.scheduled.noise_reference": 0.03}),
]


def one(job: tuple[int, int, str | None]) -> tuple[int, float, float, float, float]:
    row, seed, valve = job
    _, t0, extra = ROWS[row]
    over: dict[str, Any] = {**rig_profile("realistic", valve),
                            "plant.seed": seed, "duration": t0 + 3.0, **extra}
    if t0 > 0.0:
        over.update({"outer.tare.time": 100.0, "spectrum.kind": "steps", "spectrum.step_times": (0.0, t0),
                     "spectrum.step_values": (0.0, 1000.0), "headline_event": "step", "headline_time": t0})
    config, _ = load_scenario("constant_force", over)
    res = simulate(config)
    s = res.series
    late = s["time"] > t0 + 2.0
    bias = float(np.mean(s["force_reference"][late] - true_force(s)[late]))
    inside = np.flatnonzero(s["position"] > s["contact_position_true"])
    free = int(inside[0]) if inside.size else s["time"].size
    best = float(np.mean((s["force"] - true_force(s))[:free]))  # every free-space sample, averaged
    return (row, res.metrics["detections"]["force_offset_n"], best, bias,
            res.metrics["headline"]["steady_state_error_n"])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--valve", default=None, help="a valve profile (config/valve) on top of the sensors")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    jobs = [(r, s, args.valve) for r in range(len(ROWS)) for s in range(args.seeds)]
    progress = Progress("runs", enabled=False if args.json else None)
    got: dict[int, list[tuple[float, float, float, float]]] = {r: [] for r in range(len(ROWS))}
    with ProcessPoolExecutor() as pool:
        for i, (row, off, best, bias, sse) in enumerate(pool.map(one, jobs), 1):
            got[row].append((off, best, bias, sse))
            progress.update(i, len(jobs), "runs")
    progress.close()
    table = []
    for r, (name, _, _) in enumerate(ROWS):
        off, best, bias, sse = np.array(got[r]).T
        table.append({"row": name, "tare_error_std_n": float(off.std()), "tare_error_worst_n": float(np.abs(off).max()),
                      "best_offset_error_std_n": float(best.std()),
                      "best_offset_error_worst_n": float(np.abs(best).max()),
                      "bias_worst_n": float(np.abs(bias).max()), "steady_state_error_worst_n": float(sse.max()),
                      "correlation_bias_tare": float(np.corrcoef(off, bias)[0, 1])})
    if args.json:
        print(json.dumps(table))
        return 0
    print(f"constant force, R1{' + ' + args.valve + ' valve' if args.valve else ''}, worst over {args.seeds} seeds "
          "(true force)")
    print(f"{'':34s} {'tare err std/worst N':>21s} {'best std/worst N':>17s} {'|bias| worst N':>15s} "
          f"{'sse worst N':>12s} {'corr':>6s}")
    for w in table:
        print(f"{w['row']:34s} {w['tare_error_std_n']:9.4f} / {w['tare_error_worst_n']:.4f} "
              f"{w['best_offset_error_std_n']:8.4f} / {w['best_offset_error_worst_n']:.4f} {w['bias_worst_n']:15.4f} "
              f"{w['steady_state_error_worst_n']:12.4f} {w['correlation_bias_tare']:6.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
