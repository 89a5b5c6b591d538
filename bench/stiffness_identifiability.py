"""How well K_m can be known after the 4.2 stiffness jump at R1: the RLS's own fit and its standard deviation.

At fixed position the jump says that the model changed, not whether K_m or x_e did; only the piston's
recovery motion (0.67 mm to bring 216.7 N back to 200 N) carries information about the new K_m. The RLS
(reset to a broad prior at the detected change) is the least-squares estimate on that data, so its own
covariance is what the data allow. Prints, per time after the jump, the worst error of the fit and its std
over seeds, and how many seeds are within 2 % (issue 10's goal at 0.05 s). The controller gives K_m_hat
out only while that std is below ``estimator.rls_confidence`` (1 %); until then it holds the last confident
value and re-fits x_e_hat alone. Not a test.

    python bench/stiffness_identifiability.py --seeds 20
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.core.loop import RigLoop
from hydraulic_loading.progress import Progress
from hydraulic_loading.scenarios import load_scenario, rig_profile

AFTER = (0.01, 0.05, 0.1, 0.3)  # s after the jump


def one(job: tuple[str, int]) -> dict[float, tuple[float, float]]:
    profile, seed = job
    config, _ = load_scenario("stiffness_change", {**rig_profile(profile), "plant.seed": seed, "duration": 5.31})
    plant = config.plant
    k_new = 1.0 / (1.0 / plant.sea_stiffness + 1.0 / plant.stiffness_step_value)
    loop = RigLoop(config)
    est = loop.outer.estimator
    marks = {int(round((plant.stiffness_step_time + a) / config.run.control_period)): a for a in AFTER}
    out: dict[float, tuple[float, float]] = {}
    for k in range(1, config.run.steps + 1):
        loop.step()
        if k in marks:
            out[marks[k]] = (est.k_fit / k_new - 1.0, est.confidence()[0] / est.k_fit)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--profile", default="realistic")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    progress = Progress("runs", enabled=None if not args.json else False)
    rows = []
    with ProcessPoolExecutor() as pool:
        for i, r in enumerate(pool.map(one, [(args.profile, s) for s in range(args.seeds)]), 1):
            rows.append(r)
            progress.update(i, args.seeds, "runs")
    progress.close()
    table = {}
    for a in AFTER:
        errs = [abs(r[a][0]) * 100 for r in rows]
        stds = [r[a][1] * 100 for r in rows]
        table[a] = {"worst_error_pct": max(errs), "std_pct_min": min(stds), "std_pct_max": max(stds),
                    "seeds_within_2pct": sum(e <= 2.0 for e in errs), "seeds": len(errs)}
    if args.json:
        print(json.dumps(table))
        return 0
    print(f"RLS fit of the new K_m after the 4.2 jump, {args.profile}, {args.seeds} seeds")
    print("after s | worst |error| % | own std % (min-max) | seeds within 2 %")
    for a, v in table.items():
        print(f"{a:7.2f} | {v['worst_error_pct']:15.2f} | {v['std_pct_min']:.2f}-{v['std_pct_max']:.2f}"
              f"{'':10s} | {v['seeds_within_2pct']}/{v['seeds']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
