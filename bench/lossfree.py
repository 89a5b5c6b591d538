"""Loss-free lockstep under load (issue 31): short recorded runs, composed and separate, beside two CPU hogs; every
topic must have every sample from 0 (published == recorded). Prints the goal beside the measurement. Not a test.

    python bench/lossfree.py --composed 50 --separate 20 [--json]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from hogs import cpu_hogs

from hydraulic_loading.bags.reader import open_bag
from hydraulic_loading.contract import SERIES_TOPICS
from hydraulic_loading.progress import Progress
from hydraulic_loading.runs.graph import run_on_graph
from hydraulic_loading.scenarios import load_scenario

OVER = {"duration": 0.1, "outer.damping_mode": "variable", "safety.enforce": False}


def one(composed: bool) -> dict[str, Any]:
    """One recorded 0.1 s lockstep run: samples missing per topic (0 everywhere when loss-free)."""
    config, path = load_scenario("constant_force", OVER)
    n = config.run.steps
    with tempfile.TemporaryDirectory() as d:
        res = run_on_graph(config, path, OVER, "lockstep", composed, Path(d), record=True)
        contents = open_bag(Path(res.extra["bag"]))
        missing = {}
        for t in SERIES_TOPICS:
            stamps = {m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in contents.decoded(t)}
            missing[t] = n - len(stamps)
        clock = len(contents.decoded("/clock"))
    return {"composed": composed, "missing": sum(missing.values()), "worst_topic": max(missing, key=missing.get),
            "clock_ticks": clock, "clock_expected": n // 5, "resends": res.extra["resends"]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--composed", type=int, default=50)
    ap.add_argument("--separate", type=int, default=20)
    ap.add_argument("--hogs", type=int, default=2)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    jobs = [True] * args.composed + [False] * args.separate
    bar = Progress("loss-free runs", enabled=None if not args.json else False)
    runs = []
    with cpu_hogs(args.hogs):
        for i, composed in enumerate(jobs):
            runs.append(one(composed))
            bar.update(i + 1, len(jobs))
    bar.close()
    if args.json:
        print(json.dumps(runs, indent=1))
        return 0
    for composed, n in ((True, args.composed), (False, args.separate)):
        rs = [r for r in runs if r["composed"] == composed]
        lost = sum(r["missing"] for r in rs)
        bad = sum(r["missing"] > 0 or r["clock_ticks"] != r["clock_expected"] for r in rs)
        print(f"{'composed' if composed else 'separate'}: 0 samples lost in {n} runs beside {args.hogs} CPU hogs   "
              f"measured: {lost} samples lost, {bad} runs incomplete, {sum(r['resends'] for r in rs)} resends")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
