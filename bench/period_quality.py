"""Control quality by control_period alone (issue 29): R1 sensors + the 150 Hz and 100 Hz valves, a 1 s pre-test
zero, the default laws, worst over seeds on the true force, at each period; the goals beside the measurements.
Offline (lockstep): what the laws do at a period, apart from what a runtime holds. Not a test.

    python bench/period_quality.py --seeds 10
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.progress import pool_map
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import ScenarioError, load_scenario, pre_test_zero, rig_profile

CASES = {"constant_force": ("overshoot_pct", "settling_time_s", "steady_state_error_n"),
         "step_spectrum": ("overshoot_pct", "settling_time_s"),
         "sine": ("max_error_n", "mean_error_n", "std_error_n")}
# issue 29's goals at 0.5 and 1 ms (and at 0.2 ms: the valve issue's, which the README's table shows met)
GOALS = {("constant_force", "overshoot_pct"): 0.03, ("constant_force", "settling_time_s"): 0.25,
         ("constant_force", "steady_state_error_n"): 0.05, ("step_spectrum", "overshoot_pct"): 0.1,
         ("step_spectrum", "settling_time_s"): 0.06, ("sine", "max_error_n"): 0.3, ("sine", "mean_error_n"): 0.08,
         ("sine", "std_error_n"): 0.1}


def one(job: tuple[str, str, float, int]) -> dict[str, Any]:
    case, valve, period, seed = job
    over: dict[str, Any] = {**rig_profile("realistic", valve), "control_period": period,
                            "plant.seed": seed}
    try:
        cfg = load_scenario(case, pre_test_zero(case, over, 1.0, {}))[0]
        s = simulate(cfg).summary()
    except (ScenarioError, FloatingPointError) as exc:
        return {"job": job, "error": str(exc)}
    return {"job": job, "headline": s["headline"], "trips": [t["source"] for t in s["trips"]]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--periods", default="0.0002,0.0005,0.001")
    ap.add_argument("--valves", default="realistic,100hz")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    periods = [float(p) for p in a.periods.split(",")]
    jobs = [(c, v, p, s) for c in CASES for v in a.valves.split(",") for p in periods for s in range(a.seeds)]
    out = pool_map(one, jobs, "period quality", a.jobs, enabled=False if a.json else None)
    rows: dict[tuple[str, float], dict[str, Any]] = {}
    for r in out:
        case, valve, period, _ = r["job"]
        row = rows.setdefault((valve, period), {"trips": 0, "errors": []})
        if "error" in r:
            row["errors"].append(r["error"])
            continue
        row["trips"] += len(r["trips"])
        for m in CASES[case]:
            v = r["headline"].get(m)
            key = f"{case}:{m}"
            row[key] = None if v is None or row.get(key, 0.0) is None else max(row.get(key, 0.0), v)
    if a.json:
        print(json.dumps([{"valve": v, "period_s": p, **row} for (v, p), row in rows.items()]))
        return
    cols = [(c, m) for c in CASES for m in CASES[c]]
    print(f"worst over {a.seeds} seeds, R1 + valve, 1 s zero, true force; goal in brackets (issue 29)\n")
    print(f"{'valve':<11} {'Ts ms':>6} " + " ".join(f"{c[:5]}:{m.split('_')[0][:5]:>6}" for c, m in cols) + "  trips")
    for (valve, period), row in sorted(rows.items()):
        cells = []
        for c, m in cols:
            v = row.get(f"{c}:{m}")
            ok = v is not None and v <= GOALS[(c, m)]
            cells.append(f"{'-' if v is None else f'{v:.4g}'}{'' if ok else '!'}".rjust(12))
        print(f"{valve:<11} {period * 1e3:>6g} " + " ".join(cells) + f"  {row['trips']}"
              + (f"  refused/diverged: {row['errors'][0]}" if row["errors"] else ""))
    print("\n'!' marks a value above its goal: " + ", ".join(f"{c} {m} <= {g:g}" for (c, m), g in GOALS.items()))


if __name__ == "__main__":
    main()
