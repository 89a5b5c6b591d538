"""The control-period limit of the paper's loop (backstepping + the sampled-data RBF observer), by bisection.

The criterion of core/validation/stability.py: on the ideal bench's constant-force case (0.6 s), the valve command chatters
when the std of its step-to-step change over the last 0.3 s exceeds 0.05 V, or the run is stopped (an estimate
diverged). Each row is bisected between 0.1 ms and 10 ms to 2 %. Prints the limits beside the guard's. Not a test.

    python bench/period_limit.py
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import hydraulic_loading.core.params as params_module
from hydraulic_loading.core.config import RigConfig
from hydraulic_loading.core.validation.stability import control_period_limit
from hydraulic_loading.runs.offline import simulate

ROWS = [(1000.0, 1000.0, 1500.0), (500.0, 1000.0, 1500.0), (2000.0, 1000.0, 1500.0), (1000.0, 1000.0, 3000.0),
        (1000.0, 500.0, 750.0), (500.0, 500.0, 750.0), (250.0, 250.0, 375.0),
        (4000.0, 1000.0, 1500.0), (250.0, 1000.0, 1500.0), (1000.0, 2000.0, 3000.0), (1000.0, 1000.0, 750.0)]


def chatters(l0: float, k: float, k3: float, period: float) -> bool:
    params_module.check_control_period = lambda *a, **kw: None  # measure what the guard would refuse
    cfg = RigConfig().with_values({"duration": 0.6, "control_period": period, "observer.bandwidth": l0,
                                   "inner.k_1": k, "inner.k_2": k, "inner.k_3": k3, "inner.law": "backstepping"})
    try:
        r = simulate(cfg)
    except (FloatingPointError, ValueError):
        return True
    if r.extra["safety_action"] == "stop":
        return True
    u = r.series["valve_voltage"]
    tail = u[-int(0.3 / period):]
    return bool(len(tail) < 3 or float(np.std(np.diff(tail))) > 0.05)


def limit(row: tuple[float, float, float]) -> dict[str, Any]:
    l0, k, k3 = row
    lo, hi = 1e-4, 1e-2
    if chatters(l0, k, k3, lo):
        return {"l0": l0, "k": k, "k3": k3, "limit_ms": None}
    if not chatters(l0, k, k3, hi):
        return {"l0": l0, "k": k, "k3": k3, "limit_ms": math.inf}
    while hi / lo > 1.02:
        mid = math.sqrt(lo * hi)
        lo, hi = (lo, mid) if chatters(l0, k, k3, mid) else (mid, hi)
    from hydraulic_loading.core.params import InnerParams, ObserverParams

    guard = control_period_limit(ObserverParams(bandwidth=l0), InnerParams(k_1=k, k_2=k, k_3=k3))
    return {"l0": l0, "k": k, "k3": k3, "limit_ms": lo * 1e3, "guard_ms": guard * 1e3}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    with ProcessPoolExecutor(os.cpu_count()) as pool:
        rows = list(pool.map(limit, ROWS))
    if a.json:
        print(json.dumps(rows))
        return
    print(f"{'l0 rad/s':>9} {'k1=k2':>7} {'k3':>6} {'limit ms':>9} {'guard ms':>9}")
    for r in rows:
        print(f"{r['l0']:>9g} {r['k']:>7g} {r['k3']:>6g} {r['limit_ms']:>9.3g} {r.get('guard_ms', float('nan')):>9.3g}")


if __name__ == "__main__":
    main()
