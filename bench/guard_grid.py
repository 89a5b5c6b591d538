"""The stability guard against what the loop does (issue 29): over a grid of configurations, does the guard accept
one that then diverges or limit-cycles, or refuse one that would have met the goals? Not a test.

Grid: control period 0.1-3 ms x four observer / gain sets x the static, 150 Hz and 100 Hz valve x ideal and R1
sensors (216 configurations; R1 with a 1 s pre-test zero). Each runs constant_force for 1.5 s of programme with
every check switched off, then is judged: diverged (a stop or a non-finite force), limit-cycling (the valve
command's step-to-step change has a std above 0.05 V over the last 0.3 s, the criterion of core/validation/stability.py), or
within the goals (4.1: overshoot <= 0.1 %, settling <= 0.25 s, no trip).

    python bench/guard_grid.py            # the table and the two counts
    python bench/guard_grid.py --json
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.progress import pool_map
from hydraulic_loading.scenarios import ScenarioError, load_scenario, pre_test_zero, rig_profile

PERIODS = (1e-4, 2e-4, 3.5e-4, 5e-4, 7.5e-4, 1e-3, 1.5e-3, 2e-3, 3e-3)
GAINS = ((1000.0, 1000.0, 1500.0), (500.0, 500.0, 750.0), (250.0, 250.0, 375.0), (2000.0, 1000.0, 1500.0))
VALVES = ("ideal", "realistic", "100hz")
SENSORS = ("ideal", "realistic")


def overrides(period: float, gains: tuple[float, float, float], valve: str, sensors: str) -> dict[str, Any]:
    l0, k, k3 = gains
    return {**rig_profile(sensors, valve), "duration": 1.5, "control_period": period,
            "observer.bandwidth": l0, "inner.k_1": k, "inner.k_2": k, "inner.k_3": k3}


def _load(over: dict[str, Any], zero: bool) -> Any:
    if zero:
        over = pre_test_zero("constant_force", over, 1.0, {})
    return load_scenario("constant_force", over)[0]


def judge(job: tuple[float, tuple[float, float, float], str, str]) -> dict[str, Any]:
    from hydraulic_loading.core.config import RigConfig
    from hydraulic_loading.runs.offline import simulate

    over, zero = overrides(*job), job[3] != "ideal"
    try:
        _load(over, zero)
        accepted, reason = True, ""
    except ScenarioError as exc:
        accepted, reason = False, str(exc)
    check = RigConfig.check
    RigConfig.check = lambda self: None  # type: ignore[method-assign]  # what would it have done?
    try:
        cfg = _load(over, zero)
        r = simulate(cfg)
    except (FloatingPointError, ValueError, ScenarioError) as exc:
        return {"job": job, "accepted": accepted, "reason": reason[:160], "outcome": "diverged", "why": str(exc)[:120]}
    finally:
        RigConfig.check = check  # type: ignore[method-assign]  # the pool's worker judges the next job with it
    u = r.series["valve_voltage"]
    tail = u[-int(0.3 / cfg.run.control_period):]
    h = r.metrics["headline"]
    if r.extra["safety_action"] == "stop":
        outcome = "diverged"
    elif len(tail) > 2 and float(np.std(np.diff(tail))) > 0.05:
        outcome = "limit-cycle"
    elif (not r.extra["trips"] and h["overshoot_pct"] is not None and h["overshoot_pct"] <= 0.1
          and h["settling_time_s"] is not None and h["settling_time_s"] <= 0.25):
        outcome = "goals"
    else:
        outcome = "runs"  # stable, outside the goals
    return {"job": job, "accepted": accepted, "reason": reason[:160], "outcome": outcome,
            "overshoot_pct": h["overshoot_pct"], "settling_time_s": h["settling_time_s"]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    jobs = list(itertools.product(PERIODS, GAINS, VALVES, SENSORS))
    rows = pool_map(judge, jobs, "guard grid", a.jobs, enabled=False if a.json else None)
    false_accept = [r for r in rows if r["accepted"] and r["outcome"] in ("diverged", "limit-cycle")]
    refused = [r for r in rows if not r["accepted"]]
    false_refuse = [r for r in refused if r["outcome"] == "goals"]
    if a.json:
        print(json.dumps({"rows": rows, "false_accept": len(false_accept), "refused": len(refused),
                          "false_refuse": len(false_refuse)}, default=str))
        return
    print(f"{len(rows)} configurations: accepted {len(rows) - len(refused)}, refused {len(refused)}")
    by = {}
    for r in rows:
        key = ("accepted" if r["accepted"] else "refused", r["outcome"])
        by[key] = by.get(key, 0) + 1
    for (verdict, outcome), n in sorted(by.items()):
        print(f"  {verdict:<9} {outcome:<12} {n}")
    print(f"\naccepted and then diverged or limit-cycled: {len(false_accept)} (goal 0)")
    for r in false_accept:
        print(f"    {r['job']} -> {r['outcome']}")
    share = 100.0 * len(false_refuse) / len(refused) if refused else 0.0
    print(f"refused though it met the goals: {len(false_refuse)} of {len(refused)} refused ({share:.1f} %, goal <= 10 %)")
    for r in false_refuse[:20]:
        print(f"    {r['job']}: {r['reason'][:110]}")


if __name__ == "__main__":
    main()
