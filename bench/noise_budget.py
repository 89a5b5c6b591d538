"""Where the true-force error of the 4.4 sine comes from at R1 + the 150 Hz valve: the error budget by source.

Each row removes one more source from the realistic bench (same seeds, same schedules: a noiseless load cell
keeps ``outer.tare.noise_floor`` 1 N so the noise-scheduled loop runs at the same bandwidths):

- the default run (the tare averages the free-space approach);
- a perfect zero (the load cell's offset known exactly: ``outer.tare.time`` 0);
- ... and a noiseless load cell;
- ... and noiseless pressure sensors;
- ... and no flow disturbance (eq. 40).

For each: the worst max / mean / std of F_r - F_true over the seeds (t >= sine_start) and the RMS of the error in
frequency bands (mean over the seeds), plus the error's amplitude spectrum per row as a PNG (``--out``). The
difference between two rows is what the removed source costs.

Not a test.   python bench/noise_budget.py [--seeds 4] [--valve realistic] [--out DIR] [--json]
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

from hydraulic_loading.core.analysis.metrics import band_rms, true_force
from hydraulic_loading.progress import Progress
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario, rig_profile

ZERO = {"outer.tare.time": 0.0, "outer.tare.noise_floor": 1.0}
NO_LOAD_CELL = {**ZERO, "sensors.force_noise_std": 0.0}
NO_PRESSURE = {**NO_LOAD_CELL, "sensors.pressure_noise_std": 0.0, "sensors.pressure_bits": 24}
ROWS: list[tuple[str, dict[str, Any]]] = [
    ("default", {}),
    ("perfect zero", ZERO),
    ("... no load-cell noise", NO_LOAD_CELL),
    ("... no pressure noise", NO_PRESSURE),
    ("... no disturbance", {**NO_PRESSURE, "plant.disturbance_amplitude": 0.0}),
]
BANDS = [(0.0, 0.5), (0.5, 1.5), (1.5, 5.0), (5.0, 20.0), (20.0, 100.0), (100.0, 2500.0)]


def one(job: tuple[int, int, str]) -> tuple[int, dict[str, Any]]:
    row, seed, valve = job
    over = {**rig_profile("realistic", valve), "plant.seed": seed, **ROWS[row][1]}
    config, _ = load_scenario("sine", over)
    s = simulate(config).series
    keep = s["time"] >= config.run.sine_start
    e = (s["force_reference"] - true_force(s))[keep]
    bands = band_rms(e, config.run.control_period, BANDS)
    spec = np.abs(np.fft.rfft(e - e.mean())) ** 2
    f = np.fft.rfftfreq(e.size, config.run.control_period)
    # amplitude spectral density on a log grid (for the plot): sqrt(2 |E|^2 dt / n), N / sqrt(Hz)
    asd = np.sqrt(2.0 * spec * config.run.control_period / e.size)
    grid = np.logspace(-1, np.log10(2000.0), 60)
    idx = np.clip(np.searchsorted(f, grid), 1, f.size - 1)
    smooth = [float(np.sqrt(np.mean(asd[max(1, i - 3):i + 4] ** 2))) for i in idx]
    return row, {"max": float(np.abs(e).max()), "mean": float(np.abs(e).mean()), "std": float(e.std()),
                 "bands": bands, "asd": smooth, "grid": grid.tolist()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--valve", default="realistic", help="valve profile (config/valve): realistic, 100hz, ideal")
    ap.add_argument("--out", type=Path, default=None, help="write noise_budget.json and noise_budget.png here")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    jobs = [(r, s, args.valve) for r in range(len(ROWS)) for s in range(args.seeds)]
    progress = Progress("runs", enabled=False if args.json else None)
    got: dict[int, list[dict[str, Any]]] = {r: [] for r in range(len(ROWS))}
    with ProcessPoolExecutor() as pool:
        for i, (row, res) in enumerate(pool.map(one, jobs), 1):
            got[row].append(res)
            progress.update(i, len(jobs), "runs")
    progress.close()
    table = []
    for r, (name, _) in enumerate(ROWS):
        runs = got[r]
        table.append({"row": name, "max_error_n": max(x["max"] for x in runs),
                      "mean_error_n": max(x["mean"] for x in runs), "std_error_n": max(x["std"] for x in runs),
                      "band_rms_n": [float(np.mean([x["bands"][b] for x in runs])) for b in range(len(BANDS))],
                      "asd_n_per_sqrt_hz": [float(np.sqrt(np.mean([x["asd"][k] ** 2 for x in runs])))
                                            for k in range(len(runs[0]["asd"]))]})
    grid = got[0][0]["grid"]
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "noise_budget.json").write_text(json.dumps({"bands_hz": BANDS, "grid_hz": grid, "rows": table}))
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7.5, 4.5))
        for w in table:
            ax.loglog(grid, w["asd_n_per_sqrt_hz"], label=f'{w["row"]} (std {w["std_error_n"]:.3f} N)')
        ax.set_xlabel("frequency, Hz")
        ax.set_ylabel("F_r - F_true, N/sqrt(Hz)")
        ax.set_title(f"4.4 sine error by source (R1, valve {args.valve}, {args.seeds} seeds)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(args.out / "noise_budget.png", dpi=110)
        plt.close(fig)
    if args.json:
        print(json.dumps({"bands_hz": BANDS, "rows": [{k: v for k, v in w.items() if k != "asd_n_per_sqrt_hz"}
                                                       for w in table]}))
        return 0
    print(f"4.4 sine at R1, valve {args.valve}, worst over {args.seeds} seeds (true force); band RMS: mean over seeds")
    head = " ".join(f"{a:g}-{b:g} Hz".rjust(11) for a, b in BANDS)
    print(f"{'':24s} {'max N':>7s} {'mean N':>7s} {'std N':>7s} {head}")
    for w in table:
        bands = " ".join(f"{x:11.4f}" for x in w["band_rms_n"])
        print(f"{w['row']:24s} {w['max_error_n']:7.3f} {w['mean_error_n']:7.4f} {w['std_error_n']:7.4f} {bands}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
