"""Offline runner speed: wall time per simulated second and real-time factor, side by side.

Runs `constant_force` for 10 s at control periods 0.1, 0.2 and 0.3 ms (0.5 ms is beyond the
measured stability limit of 0.34 ms with the paper's gains, see README), interleaved so machine
noise hits all alike, best of N repeats. Also times the control step without recording, to show
what recording costs. Not a test: prints a table (or --json).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.core.loop import RigLoop
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario


def bare_loop(config) -> float:
    loop = RigLoop(config)
    n = int(round(config.run.duration / config.run.control_period))
    t0 = time.perf_counter()
    for _ in range(n):
        loop.step()
    return time.perf_counter() - t0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    periods = (1e-4, 2e-4, 3e-4)
    best: dict[tuple[str, float], float] = {}
    for _ in range(args.repeats):
        for ts in periods:
            cfg, _ = load_scenario("constant_force", {"duration": args.duration, "control_period": ts})
            wall = simulate(cfg).wall_time_s
            best[("simulate", ts)] = min(best.get(("simulate", ts), 1e9), wall)
            wall = bare_loop(cfg)
            best[("step only", ts)] = min(best.get(("step only", ts), 1e9), wall)
    rows = []
    for (what, ts), wall in sorted(best.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        rows.append({
            "what": what, "control_period_ms": ts * 1e3, "wall_s": wall,
            "wall_per_sim_s": wall / args.duration, "real_time_factor": args.duration / wall,
            "us_per_step": wall / (args.duration / ts) * 1e6,
            "step_rate_vs_simulate_0.2ms": (best[("simulate", 2e-4)] / (args.duration / 2e-4)) / (wall / (args.duration / ts)),
        })
    if args.json:
        print(json.dumps(rows))
        return 0
    print(f"{'what':<10} {'Ts ms':>6} {'wall/sim-s':>11} {'RTF':>7} {'us/step':>8} {'step rate vs simulate@0.2':>26}")
    for r in rows:
        print(f"{r['what']:<10} {r['control_period_ms']:>6.2f} {r['wall_per_sim_s']:>11.4f} {r['real_time_factor']:>7.1f} "
              f"{r['us_per_step']:>8.2f} {r['step_rate_vs_simulate_0.2ms']:>26.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
