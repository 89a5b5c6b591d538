"""Peak/valley compensation (issue 33): a two-level block programme (300 <-> 700 N and 100 <-> 900 N;
at 20 Hz 450 <-> 550 N and 400 <-> 600 N; each block revisited), at each frequency, with and without
compensation, on the nominal plant and the mismatched ones (valve gain x0.8, beta_e -30 %); R1 sensors, 150 Hz
valve, 1 s pre-test zero. The error of a cycle is the larger of its peak's and its valley's from the programmed
ones, on the true force, in % of the block's range. Not a test.

    python bench/peak_valley.py --seeds 3 --freqs 1,5,20 [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.cli.common import procedure_overrides
from hydraulic_loading.core.analysis.metrics import true_force
from hydraulic_loading.core.params import PlantParams
from hydraulic_loading.progress import Progress
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario, pre_test_zero, rig_profile

BLOCKS = (("A", 500.0, 200.0), ("B", 500.0, 400.0))  # name, mean, amplitude: 300 <-> 700 N and 100 <-> 900 N
# at 20 Hz the valve's top speed (1.15 m/s over K_m 23 kN/m) allows at most ~210 N of amplitude: 450 <-> 550, 400 <-> 600
FAST = (("A", 500.0, 50.0), ("B", 500.0, 100.0))


def blocks(freq: float) -> tuple[tuple[str, float, float], ...]:
    return FAST if freq > 10.0 else BLOCKS
COUNT = 20
PLANTS = {"nominal": {}, "valve gain x0.8": {"plant.valve_flow_gain": 0.8 * PlantParams().valve_flow_gain},
          "beta_e -30 %": {"plant.bulk_modulus": 0.7 * PlantParams().bulk_modulus}}


def _procedure(freq: float, gain: float) -> str:
    text_blocks = "\n".join(
        f"        - {{name: {n}, cycles: {{mean: {m}, amplitude: {a}, frequency: {freq}, count: {COUNT}}}}}"
        for n, m, a in blocks(freq))
    pvc = f"peak_valley_compensation: {{gain: {gain}}}\n" if gain > 0 else ""
    text = (f"name: blocks\nmax_duration: {2 + 4 * COUNT / freq + 2}\n{pvc}steps:\n"
            f"  - {{ramp: {{level: 500.0, duration: 1.0}}}}\n  - block:\n      repeat: 2\n      steps:\n{text_blocks}\n")
    path = Path(tempfile.mkdtemp()) / "p.yaml"
    path.write_text(text)
    return str(path)


def one(job: tuple[float, float, str, int]) -> dict[str, Any]:
    freq, gain, plant, seed = job
    over = {**rig_profile("realistic", "realistic"), **procedure_overrides(_procedure(freq, gain), {}),
            **PLANTS[plant], "plant.seed": seed}
    over = pre_test_zero("constant_force", over, 1.0)
    config = load_scenario("constant_force", over)[0]
    r = simulate(config)
    s, f = r.series, true_force(r.series)
    t = s["time"]
    out = []
    for rec in r.extra["procedure"]["step_records"][1:]:  # the four blocks
        mean, amp = next((m, a) for n, m, a in blocks(freq) if n == rec["name"])
        errs = []
        for c in range(COUNT):
            w = (t >= rec["start_time_s"] + c / freq) & (t < rec["start_time_s"] + (c + 1) / freq)
            if not w.any():
                break
            errs.append(100.0 * max(abs(f[w].max() - (mean + amp)), abs(f[w].min() - (mean - amp))) / (2 * amp))
        within = next((i + 1 for i in range(len(errs)) if max(errs[i:]) <= 1.0), None)
        out.append({"block": rec["name"], "first_error_pct": errs[0], "last_error_pct": errs[-1],
                    "cycles_to_1pct": within})
    trips = [tr["source"] for tr in r.extra["trips"] if tr["action"] != "indicate"]
    return {"freq": freq, "gain": gain, "plant": plant, "seed": seed, "blocks": out, "trips": trips}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--freqs", default="1,5,20")
    ap.add_argument("--gain", type=float, default=0.7)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    freqs = [float(v) for v in args.freqs.split(",")]
    jobs = [(f, g, p, s) for f in freqs for g in (0.0, args.gain) for p in PLANTS for s in range(args.seeds)
            if g > 0 or p == "nominal"]
    bar = Progress("peak/valley", enabled=None if not args.json else False)
    results = []
    with ProcessPoolExecutor(args.jobs) as pool:
        for i, res in enumerate(pool.map(one, jobs)):
            results.append(res)
            bar.update(i + 1, len(jobs))
    bar.close()
    if args.json:
        print(json.dumps(results, indent=1))
        return 0
    print("goal: each new block within 1 % of its range in <= 10 cycles, a revisited block in its first cycle")
    for f in freqs:
        for g in (0.0, args.gain):
            for p in PLANTS:
                rs = [r for r in results if r["freq"] == f and r["gain"] == g and r["plant"] == p]
                if not rs:
                    continue
                new = [b for r in rs for b in r["blocks"][:2]]
                again = [b for r in rs for b in r["blocks"][2:]]
                worst_new = max((b["cycles_to_1pct"] or 99) for b in new)
                worst_again = max(b["first_error_pct"] for b in again)
                last = max(b["last_error_pct"] for r in rs for b in r["blocks"])
                print(f"{f:g} Hz {'compensated' if g else 'off':11s} {p:16s} new block within 1 %: "
                      f"{'never' if worst_new == 99 else f'{worst_new} cycles'}; revisited first cycle "
                      f"{worst_again:.2f} %; last cycle {last:.2f} %; trips {sorted({t for r in rs for t in r['trips']})}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
