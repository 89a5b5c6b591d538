"""Robustness sweep of the default (scheduled) law over specimen stiffness and contact position.

Constant-force case, 1.5 s, K_1 in 2e4..5e5 N/m x x_e in 0.05..0.15 m (7 x 5), optionally with
sensor noise (0.05 N, 0.5 um). Reports divergence, the true-force overshoot, the peak contact force
above the reference (approach protection: <= 2 %), settling and steady-state error. Not a test
(test/test_beyond_paper.py checks the corners).
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.core.analysis.metrics import LoadEvent, event_metrics
from hydraulic_loading.progress import Progress
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--noise", action="store_true")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    ks = [2e4, 5e4, 1e5, 1.5e5, 2e5, 3e5, 5e5]
    xes = [0.05, 0.075, 0.1, 0.125, 0.15]
    rows = []
    bar = Progress("robustness", enabled=None if not args.json else False)
    grid = list(itertools.product(ks, xes))
    for i, (k1, xe) in enumerate(grid, start=1):
        over = {"plant.specimen_stiffness": k1, "plant.contact_position": xe, "duration": 1.5}
        if args.noise:
            over.update({"sensors.force_noise_std": 0.05, "sensors.position_noise_std": 5e-7, "plant.seed": i})
        config, _ = load_scenario("constant_force", over)
        try:
            s = simulate(config).series
        except Exception as exc:
            rows.append({"k1": k1, "x_e": xe, "diverged": True, "error": str(exc)})
            continue
        f = np.maximum(s["stiffness_true"] * (s["position"] - s["contact_position_true"]), 0.0)
        m = event_metrics(s["time"], f, s["force_reference"], LoadEvent("approach", 0.0, 0.0, 1000.0), 1.5)
        rows.append({"k1": k1, "x_e": xe, "diverged": False, "overshoot_pct": m.overshoot_pct,
                     "peak_above_ref_n": float(np.max(f - s["force_reference"])), "settling_s": m.settling_time_s,
                     "sse_n": m.steady_state_error_n})
        bar.update(i, len(grid), "runs")
    bar.close()
    if args.json:
        print(json.dumps(rows))
        return 0
    print(f"{'K_1 N/m':>9} {'x_e m':>6} {'overshoot %':>12} {'peak above F_r N':>17} {'settling s':>11} {'sse N':>8}")
    for r in rows:
        if r["diverged"]:
            print(f"{r['k1']:>9.0e} {r['x_e']:>6} DIVERGED {r['error']}")
        else:
            print(f"{r['k1']:>9.0e} {r['x_e']:>6} {r['overshoot_pct']:>12.4f} {r['peak_above_ref_n']:>17.3f} "
                  f"{r['settling_s']:>11.4f} {r['sse_n']:>8.5f}")
    ok = [r for r in rows if not r["diverged"]]
    print(f"\n{len(rows) - len(ok)} diverged of {len(rows)}; worst overshoot {max(r['overshoot_pct'] for r in ok):.4f} %, "
          f"worst peak above F_r {max(r['peak_above_ref_n'] for r in ok):.3f} N (limit 20 N)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
