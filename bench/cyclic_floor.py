"""The cyclic compensation's learning-rate floor against the 4.4 sine's tail: fixed floors and the adapted one.

Rows: ``outer.harmonic.tracking_gain`` (gamma_t) held at 2, 1 and 0.5 1/s (``outer.harmonic.adaptive_floor``
false) and 0.5 1/s with the floor adapted (the realistic profiles' default). Columns: R1 + the 150 Hz valve,
R1 + the 100 Hz valve, and the 100 Hz valve with 20 % less flow gain than the controller's model (its periodic
error moves with the 0.1 Hz disturbance). Every run is the sine (4.4) after a 1 s pre-test zero; the table
gives max / mean / std of F_r - F_true (t >= sine_start), worst over the seeds, the number of seeds whose max is
above the 0.15 N goal, and the median max. ``--decompose SEED`` also splits that seed's worst 0.1 s (150 Hz, the
first and the last row) into the command's terms, each with its mean cycle removed.

Not a test.   python bench/cyclic_floor.py [--seeds 10] [--decompose SEED] [--json]   (docs/results.md: --seeds 40)
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.core.analysis.metrics import true_force
from hydraulic_loading.core.params import PlantParams
from hydraulic_loading.progress import Progress
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario, pre_test_zero, rig_profile

K_T = PlantParams().valve_flow_gain  # the plant's valve flow gain (Table 1), m^3/(s V sqrt(Pa))
ROWS: list[tuple[str, dict[str, Any]]] = [
    ("2 1/s fixed", {"outer.harmonic.tracking_gain": 2.0, "outer.harmonic.adaptive_floor": False}),
    ("1 1/s fixed", {"outer.harmonic.tracking_gain": 1.0, "outer.harmonic.adaptive_floor": False}),
    ("0.5 1/s fixed", {"outer.harmonic.tracking_gain": 0.5, "outer.harmonic.adaptive_floor": False}),
    ("0.5 1/s adapted", {"outer.harmonic.tracking_gain": 0.5, "outer.harmonic.adaptive_floor": True}),
]
BENCHES: list[tuple[str, str, dict[str, Any]]] = [
    ("150 Hz", "realistic", {}),
    ("100 Hz", "100hz", {}),
    ("100 Hz, kq x0.8", "100hz", {"plant.valve_flow_gain": K_T * 0.8}),
]
GOAL_MAX = 0.15  # N, issue 14's 4.4 max


def _run(row: int, bench: int, seed: int) -> tuple[Any, float]:
    """One sine run after a 1 s zero: (the run, the bench time its statistics start)."""
    _, valve, plant = BENCHES[bench]
    over = {**rig_profile("realistic", valve), **plant, "plant.seed": seed, **ROWS[row][1]}
    config, _ = load_scenario("sine", pre_test_zero("sine", over, 1.0))
    return simulate(config), config.spectrum.start_time + config.run.sine_start


def one(job: tuple[int, int, int]) -> tuple[int, int, dict[str, float]]:
    row, bench, seed = job
    h = _run(row, bench, seed)[0].metrics["headline"]  # true force, t >= sine_start
    return row, bench, {"max": h["max_error_n"], "mean": h["mean_error_n"], "std": h["std_error_n"]}


def decompose(seed: int, row: int) -> list[tuple[str, float]]:
    """One row's worst sample at 150 Hz: each term's 0.1 s mean there, its mean 1 Hz cycle removed."""
    result, begin = _run(row, 0, seed)
    s = result.series
    t, k, xe = s["time"], s["stiffness_true"], s["contact_position_true"]
    err = s["force_reference"] - true_force(s)
    terms = {
        "F_r - F_true": err,
        "model, F_r - K (x_r - x_e)": s["force_reference"] - k * (s["reference_position"] - xe),
        "corrections (e, integral, cyclic)": -k * (s["raw_position_command"] - s["reference_position"]),
        "command filter": -k * (s["position_command"] - s["raw_position_command"]),
        "position loop, x_c - x_p": -k * (s["position"] - s["position_command"]),
    }
    start = int(np.searchsorted(t, begin))
    per = int(round(1.0 / (t[1] - t[0])))  # samples per 1 Hz cycle
    n = (t.size - start) // per
    worst = int(np.argmax(np.abs(err[start:start + n * per])))
    window = slice(max(0, worst - per // 20), worst + per // 20)
    out = []
    for name, x in terms.items():
        cycles = x[start:start + n * per].reshape(n, per)
        out.append((name, float((cycles - cycles.mean(axis=0)).ravel()[window].mean())))
    out.append(("at t (s)", float(t[start + worst])))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--decompose", type=int, default=None, metavar="SEED")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    jobs = [(r, b, s) for r in range(len(ROWS)) for b in range(len(BENCHES)) for s in range(args.seeds)]
    progress = Progress("runs", enabled=False if args.json else None)
    got: dict[tuple[int, int], list[dict[str, float]]] = {}
    with ProcessPoolExecutor() as pool:
        for i, (row, bench, res) in enumerate(pool.map(one, jobs), 1):
            got.setdefault((row, bench), []).append(res)
            progress.update(i, len(jobs), "runs")
    progress.close()
    table = []
    for r, (name, _) in enumerate(ROWS if args.seeds > 0 else []):  # --seeds 0: only --decompose
        cells = {}
        for b, (bench, _, _) in enumerate(BENCHES):
            runs = got[(r, b)]
            maxes = sorted(x["max"] for x in runs)
            cells[bench] = {"max_error_n": maxes[-1], "mean_error_n": max(x["mean"] for x in runs),
                            "std_error_n": max(x["std"] for x in runs), "median_max_n": float(np.median(maxes)),
                            "seeds_above_goal": sum(m > GOAL_MAX for m in maxes)}
        table.append({"row": name, "benches": cells})
    parts = None if args.decompose is None else {ROWS[r][0]: decompose(args.decompose, r) for r in (0, len(ROWS) - 1)}
    if args.json:
        print(json.dumps({"seeds": args.seeds, "rows": table, "decompose": parts}))
        return 0
    if table:
        print(f"4.4 sine at R1 after a 1 s zero, worst over {args.seeds} seeds (true force): max / mean / std N "
              f"(seeds with max > {GOAL_MAX} N; median max)")
        print(f"{'harmonic_tracking_gain':24s}" + "".join(f"{b:>38s}" for b, _, _ in BENCHES))
    for w in table:
        cells = "".join(f"{c['max_error_n']:9.3f} / {c['mean_error_n']:.3f} / {c['std_error_n']:.3f} "
                        f"({c['seeds_above_goal']}; {c['median_max_n']:.3f})" for c in w["benches"].values())
        print(f"{w['row']:24s}{cells}")
    for row, terms in (parts or {}).items():
        print(f"\nseed {args.decompose}, 150 Hz, {row}: the worst 0.1 s, each term's mean cycle removed (N)")
        for name, v in terms:
            print(f"  {name:36s} {v:+.4f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
