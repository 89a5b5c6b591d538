"""Where the 4.1 steady-state error at R1 + a lagging valve comes from, seed by seed (issue 14).

The metric (core.analysis.metrics) is mean |F_r - F_1| over the last second. Over that window the error e = F_r - F_1 is
its mean m plus a jitter j (what a 20 ms moving mean removes: the LVDT and the pressure sensors through the
position loop). Since F_1 = F_meas - n - o (n the load cell's noise, o its offset, 0 on the bench) and the loop
sees F_meas - o_hat (o_hat the tare's offset), the window's mean splits exactly into three measured parts:

    m = mean(F_r - (F_meas - o_hat))   the loop's residual on the force it measures
      + mean(n)                        the load cell's own noise over the window
      - o_hat                          the tare's error

A loop that holds the measured force at F_r over the window (any force loop faster than 1 rad/s) leaves the
second part in the true force whatever its design; for white noise its std is sigma_F sqrt(T_s / 1 s), 0.014 N
at R1 (1 N at 0.2 ms). The third is sigma_F / sqrt(N) for the N free-space readings the tare averaged. Rows:

- the default run (with the pre-test zero, ``--zero``);
- a perfect zero (``outer.tare.time`` 0, the noise floor kept at 1 N so the loop runs at the same bandwidths);
- no flow disturbance (eq. 40);
- no tracking integral (``outer.hold.tracking_bandwidth`` 0): the static programme's load-cell loops still run
  ten times slower (``outer.hold.bandwidth_scale`` 0.1), so they average the load cell over longer than the
  window, but leave the disturbance the position loop does not reject;
- session 12's loop: no slower static programme either (``outer.hold.bandwidth_scale`` 1).

For each row: the worst and mean steady state over the seeds, the seeds above the 0.04 N goal, and the std over the
seeds of m and of each part (with the two noise floors above for comparison). ``--out DIR`` writes the numbers and a
PNG of the default row seed by seed. Not a test.

    python bench/steady_state_budget.py [--seeds 40] [--first-seed 0] [--zero 1.0] [--valve realistic] [--out DIR] [--json]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.core.analysis.metrics import STEADY_WINDOW, true_force
from hydraulic_loading.progress import Progress
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario, pre_test_zero, rig_profile

GOAL_N = 0.04  # issue 14, 4.1 steady state
NO_TRACKING = {"outer.hold.tracking_bandwidth": 0.0}
ROWS: list[tuple[str, dict[str, Any]]] = [
    ("default", {}),
    ("perfect zero", {"outer.tare.time": 0.0, "outer.tare.noise_floor": 1.0}),
    ("no disturbance", {"plant.disturbance_amplitude": 0.0}),
    ("no tracking integral", NO_TRACKING),
    ("session 12 (no hold)", {**NO_TRACKING, "outer.hold.bandwidth_scale": 1.0}),
]
JITTER_SAMPLES = 100  # 20 ms at 0.2 ms: the moving mean that separates the jitter


def one(job: tuple[int, int, float, str]) -> tuple[int, dict[str, Any]]:
    row, seed, zero, valve = job
    over = {**rig_profile("realistic", valve), "plant.seed": seed, **ROWS[row][1]}
    config, _ = load_scenario("constant_force", pre_test_zero("constant_force", over, zero) if zero else over)
    res = simulate(config)
    s = res.series
    t = s["time"]
    offset = float(res.metrics["detections"]["force_offset_n"])
    f1 = true_force(s)
    w = t >= t[-1] - STEADY_WINDOW
    e = (s["force_reference"] - f1)[w]
    k = JITTER_SAMPLES
    slow = np.convolve(e, np.ones(k) / k, mode="same")
    contact = np.flatnonzero(s["in_contact"] > 0.5)
    return row, {
        "seed": seed,
        "steady_state_error_n": res.metrics["headline"]["steady_state_error_n"],
        "mean_n": float(e.mean()),
        "residual_n": float((s["force_reference"] - (s["force"] - offset))[w].mean()),
        "noise_n": float((s["force"] - f1)[w].mean()),
        "tare_n": -offset,
        "jitter_n": float((e - slow)[k:-k].std()),
        "sigma_f_n": float(res.metrics["detections"]["force_noise_n"]),
        "tare_samples": int(contact[0]) if contact.size else int(t.size),
        "period_s": config.run.control_period,
    }


def summarise(runs: list[dict[str, Any]]) -> dict[str, Any]:
    sse = np.array([r["steady_state_error_n"] for r in runs], dtype=float)
    col = {k: np.array([r[k] for r in runs]) for k in ("mean_n", "residual_n", "noise_n", "tare_n", "jitter_n")}
    sigma = float(np.mean([r["sigma_f_n"] for r in runs]))
    period = runs[0]["period_s"]
    return {
        "worst_n": float(np.nanmax(sse)), "mean_n": float(np.nanmean(sse)), "above_goal": int(np.sum(sse > GOAL_N)),
        "seeds": len(runs),
        "m_mean_n": float(col["mean_n"].mean()),
        **{f"{k[:-2]}_std_n": float(v.std()) for k, v in col.items() if k != "jitter_n"},
        "jitter_n": float(col["jitter_n"].mean()),
        "noise_floor_n": sigma * math.sqrt(period / STEADY_WINDOW),
        "tare_floor_n": float(np.mean([sigma / math.sqrt(r["tare_samples"]) for r in runs])),
    }


def plot(runs: list[dict[str, Any]], path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = sorted(runs, key=lambda r: r["steady_state_error_n"])
    x = np.arange(len(runs))
    fig, ax = plt.subplots(figsize=(8.5, 4.5))
    ax.bar(x, [r["steady_state_error_n"] for r in runs], color="0.8", label="steady state, mean |F_r - F_1| (1 s)")
    ax.plot(x, [r["mean_n"] for r in runs], "ko", ms=4, label="m: the window's mean of F_r - F_1")
    ax.plot(x, [r["tare_n"] for r in runs], "v", ms=4, label="... the tare's error")
    ax.plot(x, [r["noise_n"] for r in runs], "^", ms=4, label="... the load cell's noise over the window")
    ax.plot(x, [r["residual_n"] for r in runs], "s", ms=3, label="... the loop's residual on the measured force")
    ax.axhline(GOAL_N, color="r", lw=1, ls="--", label=f"goal {GOAL_N} N")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xticks(x, [str(r["seed"]) for r in runs], fontsize=6, rotation=90)
    ax.set_xlabel("seed (sorted by the steady state)")
    ax.set_ylabel("N")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=40)
    ap.add_argument("--first-seed", type=int, default=0, help="seeds FIRST ... FIRST + SEEDS - 1")
    ap.add_argument("--zero", type=float, default=1.0, help="pre-test zero before the programme, s (0: none)")
    ap.add_argument("--valve", default="realistic", help="valve profile (config/valve): realistic, 100hz, ideal")
    ap.add_argument("--rows", default="all", help="comma-separated row numbers (0 = default) or all")
    ap.add_argument("--out", type=Path, default=None, help="write steady_state_budget.json and .png here")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = range(len(ROWS)) if args.rows == "all" else [int(r) for r in args.rows.split(",")]
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    jobs = [(r, s, args.zero, args.valve) for r in rows for s in seeds]
    progress = Progress("runs", enabled=False if args.json else None)
    got: dict[int, list[dict[str, Any]]] = {r: [] for r in rows}
    with ProcessPoolExecutor() as pool:
        for i, (row, res) in enumerate(pool.map(one, jobs), 1):
            got[row].append(res)
            progress.update(i, len(jobs), "runs")
    progress.close()
    table = [{"row": ROWS[r][0], **summarise(got[r])} for r in rows]
    where = f"4.1 at R1, valve {args.valve}, {args.zero:g} s zero, seeds {seeds[0]}-{seeds[-1]}"
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "steady_state_budget.json").write_text(json.dumps({"rows": table, "runs": got}, indent=1))
        if rows[0] == 0:
            plot(got[0], args.out / "steady_state_budget.png", f"{where}: the window's mean error by part")
    if args.json:
        print(json.dumps({"where": where, "rows": table}))
        return 0
    print(f"{where}: steady state = mean |F_r - F_1| over the last {STEADY_WINDOW:g} s (goal {GOAL_N} N);")
    print("m = the window's mean error = residual + load-cell noise + tare (std over the seeds, N)")
    print(f"{'':22s} {'worst':>7s} {'mean':>7s} {'>goal':>5s} {'m avg':>7s} {'m std':>7s} {'resid':>7s} "
          f"{'noise':>7s} {'tare':>7s} {'jitter':>7s}")
    for w in table:
        print(f"{w['row']:22s} {w['worst_n']:7.4f} {w['mean_n']:7.4f} {w['above_goal']:5d} {w['m_mean_n']:7.4f} "
              f"{w['mean_std_n']:7.4f} {w['residual_std_n']:7.4f} {w['noise_std_n']:7.4f} {w['tare_std_n']:7.4f} "
              f"{w['jitter_n']:7.4f}")
    w = table[0]
    print(f"floors: the load cell over the window sigma_F sqrt(T_s / {STEADY_WINDOW:g} s) = {w['noise_floor_n']:.4f} N; "
          f"the tare sigma_F / sqrt(N) = {w['tare_floor_n']:.4f} N")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
