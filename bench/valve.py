"""Valve report (issue 14): the default laws with the realistic sensors (R1) and a lagging servo valve.

Benches: R1 + the 150 Hz valve (config/valve/realistic) and R1 + the 100 Hz valve, the four paper cases over
seeds, worst case; both benches again with the plant off the controller's model (valve flow gain x0.8 /
x1.25, bulk modulus -30 %, leakage x3; the controller keeps its nominal model); the position-loop margins
measured by the stepped-sine test on each; and the classical law on the ideal bench against the paper's
backstepping. Prints the goals next to the measurements. Not a test.

    python bench/valve.py --seeds 10
    python bench/valve.py --seeds 10 --zero 1.0   # the R1 benches after a 1 s pre-test zero (spectrum.start_time)
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.paper import CASES
from hydraulic_loading.progress import Progress
from hydraulic_loading.runs.freqresp import run_freqresp
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario, pre_test_zero, rig_profile

K_T, BETA, C_T = 2.3938e-8, 6.9e8, 1.55e-12
MISMATCH = {"kq x0.8": {"plant.valve_flow_gain": K_T * 0.8}, "kq x1.25": {"plant.valve_flow_gain": K_T * 1.25},
            "beta -30%": {"plant.bulk_modulus": BETA * 0.7}, "leak x3": {"plant.leakage_coefficient": C_T * 3}}
HEAD = ("overshoot_pct", "settling_time_s", "steady_state_error_n", "max_error_n", "mean_error_n", "std_error_n")


def bench_overrides(bench: str) -> dict[str, Any]:
    if bench == "ideal/backstepping":
        return {"inner.law": "backstepping"}
    if bench == "ideal/classical":
        return {"inner.law": "classical"}
    base, _, plant = bench.partition(" ")
    valve = "100hz" if base == "R1+100Hz" else "realistic"
    return {**rig_profile("realistic", valve), **(MISMATCH[plant] if plant else {})}


def one(job: tuple[str, str, int, float]) -> dict[str, Any]:
    bench, case, seed, zero = job
    over = {**bench_overrides(bench), "plant.seed": seed}
    config, _ = load_scenario(case, pre_test_zero(case, over, zero) if bench.startswith("R1") else over)
    res = simulate(config)
    m = res.metrics
    u = np.asarray(res.series["valve_voltage"])
    row = {"bench": bench, "case": case, "seed": seed, **{k: m["headline"].get(k) for k in HEAD}}
    row["max_abs_u_v"] = float(np.max(np.abs(u)))
    row["saturated_pct"] = float(np.mean(np.asarray(res.series["valve_saturated"]) > 0.5) * 100)
    row["high_frequency_rms_v"] = m["valve"]["high_frequency_rms_v"]
    row["trips"] = [t["source"] for t in res.extra["trips"]]
    return row


def margins(bench: str) -> dict[str, Any]:
    config, _ = load_scenario("constant_force", bench_overrides(bench))
    pos = run_freqresp(config, ("position",), 10.0, 300.0, 30, jobs=1)["position"]
    return {"bench": bench, **{k: pos[k] for k in ("gain_margin_db", "phase_margin_deg", "bandwidth_hz")}}


def _fmt(v: Any) -> str:
    return "-" if v is None else (f"{v:.4g}" if isinstance(v, float) else str(v))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--zero", type=float, default=0.0, help="a pre-test zero of this many seconds before each R1 "
                    "case (spectrum.start_time; the plant's stiffness change moves with it)")
    ap.add_argument("--mismatched", choices=("150hz", "100hz", "both"), default="both",
                    help="which valve's bench runs on the mismatched plants")
    ap.add_argument("--out", help="write valve.json here")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    main_benches = ["R1+150Hz", "R1+100Hz"]
    at = {"150hz": ["R1+150Hz"], "100hz": ["R1+100Hz"], "both": main_benches}[args.mismatched]
    mis = [f"{b} {n}" for b in at for n in MISMATCH]
    z = args.zero
    jobs = [(b, c, s, z) for b in main_benches for c in CASES for s in range(args.seeds)]
    jobs += [(b, c, s, z) for b in mis for c in ("constant_force", "step_spectrum", "sine") for s in range(args.seeds)]
    jobs += [(b, c, 0, z) for b in ("ideal/backstepping", "ideal/classical") for c in CASES]
    bar = Progress("valve", enabled=None if not args.json else False)
    rows: list[dict[str, Any]] = []
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for i, r in enumerate(pool.map(one, jobs, chunksize=2), start=1):
            rows.append(r)
            bar.update(i, len(jobs), "runs")
        marg = list(pool.map(margins, [*main_benches, *mis]))
    bar.close()
    worst: list[dict[str, Any]] = []
    for b in dict.fromkeys(r["bench"] for r in rows):
        for c in CASES:
            rs = [r for r in rows if r["bench"] == b and r["case"] == c]
            if not rs:
                continue
            w: dict[str, Any] = {"bench": b, "case": c, "seeds": len(rs)}
            for k in (*HEAD, "max_abs_u_v", "saturated_pct", "high_frequency_rms_v"):
                vals = [abs(r[k]) for r in rs if r[k] is not None]
                w[k] = max(vals) if vals else None
            w["runs_with_trips"] = sum(1 for r in rs if r["trips"])
            worst.append(w)
    doc = {"worst": worst, "margins": marg}
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        (Path(args.out) / "valve.json").write_text(json.dumps({**doc, "runs": rows}, indent=1))
    if args.json:
        print(json.dumps(doc))
        return 0
    cols = ["bench", "case", "seeds", *HEAD, "max_abs_u_v", "saturated_pct", "high_frequency_rms_v", "runs_with_trips"]
    if z > 0.0:
        print(f"R1 benches after a {z:g} s pre-test zero (spectrum.start_time)\n")
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for w in worst:
        print("| " + " | ".join(_fmt(w[c]) for c in cols) + " |")
    print("\nposition-loop margins, measured (stepped sine 10-300 Hz, 30 points, R1):")
    for m in marg:
        print(f"  {m['bench']:<22} {m['gain_margin_db']:6.1f} dB  {m['phase_margin_deg']:5.0f} deg  -3 dB "
              f"{m['bandwidth_hz']:5.1f} Hz")
    print("\ngoals (issue 14, R1 + 150 / 100 Hz, worst over seeds): margins >= 12 dB / 55 deg nominal, >= 8 dB / 45 deg "
          "mismatched; 4.1 <= 0.02 % / 0.2 s / 0.04 N; 4.2 back within 2 % <= 0.05 s; 4.3 <= 0.05 % / 0.05 s; "
          "4.4 <= 0.15 / 0.04 / 0.05 N; never saturated, |u| <= 8 V, HF RMS <= 0.02 V; mismatched 4.1 <= 0.2 %, "
          "4.3 <= 1 %, 4.4 max <= 0.5 N; ideal bench: classical within 20 % of backstepping")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
