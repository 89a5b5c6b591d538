"""Realism report: every law x the four paper cases x seeds x sensor profiles, worst case over seeds.

Profiles (config/sensors): ideal, r0.5, realistic (R1), r2. Metrics on the true force (ground truth);
false detections counted: contact reported while the piston is clear of the specimen, estimator
change detections beyond the one the 4.2 stiffness jump calls for, and every limit trip. Prints a
table (or JSON with --json), writes realism.json and realism.png with --out. Not a test.

    python bench/realism.py --seeds 20 --out out/realism
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.paper import CASES
from hydraulic_loading.progress import Progress
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario, rig_profile

PROFILES = ("ideal", "r0.5", "realistic", "r2")
LAWS = ("scheduled", "fixed", "variable")
METRICS = {  # metric -> where it lives in the summary
    "overshoot_pct": "headline", "settling_time_s": "headline", "steady_state_error_n": "headline",
    "max_error_n": "headline", "mean_error_n": "headline", "std_error_n": "headline",
    "peak_contact_overshoot_n": "contact", "stiffness_error_pct": "estimator",
    "high_frequency_rms_v": "valve",
}


def one(job: tuple[str, str, str, int]) -> dict[str, Any]:
    case, law, profile, seed = job
    over = {**rig_profile(profile), "outer.damping_mode": law, "plant.seed": seed}
    if law != "scheduled":  # the paper's laws with the paper's inner loop and its filter, as on the ideal bench:
        # its scheme as a whole (the realistic profiles set ours: the classical law, 600 rad/s, with which the fixed
        # law's sine error grows from 12.8 to 16.1 N and it trips in 4 of 20 seeds at R1)
        over.update({"inner.law": "backstepping", "inner.command_filter_bandwidth": 750.0})
    config, _ = load_scenario(case, over)
    res = simulate(config)
    m = res.metrics
    row: dict[str, Any] = {"case": case, "law": law, "profile": profile, "seed": seed}
    for name, part in METRICS.items():
        row[name] = m[part].get(name)
    row["contact_position_error_um"] = m["estimator"]["contact_position_error_m"] * 1e6
    row["false_contact_samples"] = m["detections"]["false_contact_samples"]
    expected = 1 if case == "stiffness_change" else 0
    row["false_changes"] = max(0, m["detections"]["estimator_resets"] - expected)
    row["trips"] = [t["source"] for t in res.extra["trips"]]
    return row


def worst(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Worst case over seeds per (case, law, profile): max of every |metric|, sums of false detections."""
    groups: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault((r["case"], r["law"], r["profile"]), []).append(r)
    out = []
    for (case, law, profile), rs in groups.items():
        w: dict[str, Any] = {"case": case, "law": law, "profile": profile, "seeds": len(rs)}
        for name in (*METRICS, "contact_position_error_um"):
            vals = [abs(r[name]) for r in rs if r[name] is not None]
            w[name] = max(vals) if vals else None
        w["false_contact_samples"] = sum(r["false_contact_samples"] for r in rs)
        w["false_changes"] = sum(r["false_changes"] for r in rs)
        w["runs_with_trips"] = sum(1 for r in rs if r["trips"])
        out.append(w)
    return out


def _fmt(v: Any) -> str:
    return "-" if v is None else (f"{v:.4g}" if isinstance(v, float) else str(v))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--laws", default=",".join(LAWS))
    ap.add_argument("--profiles", default=",".join(PROFILES))
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", help="write realism.json and realism.png here")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    jobs = [(c, law, p, s) for c in args.cases.split(",") for law in args.laws.split(",")
            for p in args.profiles.split(",") for s in range(args.seeds)]
    bar = Progress("realism", enabled=None if not args.json else False)
    rows = []
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for i, r in enumerate(pool.map(one, jobs, chunksize=2), start=1):
            rows.append(r)
            bar.update(i, len(jobs), "runs")
    bar.close()
    table = worst(rows)
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "realism.json").write_text(json.dumps({"worst": table, "runs": rows}, indent=1))
        plot(table, out / "realism.png")
    if args.json:
        print(json.dumps({"worst": table}))
        return 0
    cols = ["case", "law", "profile", "seeds", *METRICS, "contact_position_error_um", "false_contact_samples",
            "false_changes", "runs_with_trips"]
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for w in sorted(table, key=lambda r: (CASES.index(r["case"]), LAWS.index(r["law"]), PROFILES.index(r["profile"]))):
        print("| " + " | ".join(_fmt(w[c]) for c in cols) + " |")
    return 0


def plot(table: list[dict[str, Any]], path: Path) -> None:
    """Worst-case headline error per case and profile, one line per law."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    key = {"constant_force": "steady_state_error_n", "stiffness_change": "steady_state_error_n",
           "step_spectrum": "overshoot_pct", "sine": "max_error_n"}
    fig, axes = plt.subplots(1, len(CASES), figsize=(4 * len(CASES), 3.2))
    for ax, case in zip(axes, CASES, strict=True):
        for law in LAWS:
            pts = [(PROFILES.index(w["profile"]), w[key[case]]) for w in table
                   if w["case"] == case and w["law"] == law and w[key[case]] is not None]
            if pts:
                pts.sort()
                ax.semilogy([PROFILES[i] for i, _ in pts], [max(v, 1e-6) for _, v in pts], marker="o", label=law)
        ax.set_title(f"{case}: worst {key[case]}")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
