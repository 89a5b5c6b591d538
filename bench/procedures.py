"""Long tests (issue 32): each goal beside its measurement, on the realistic bench (R1 sensors, 150 Hz valve, 1 s
pre-test zero) unless said. Not a test.

- end of test at a 10 % stiffness drop (the cycle where the per-cycle true stiffness first falls 10 % below its
  reference), over seeds, and no false end without degradation;
- rainflow of the measured force against the programmed cycles, across a supervisor hold and reset mid-block;
- offline speed of a procedure, extrapolated to a 100 000-cycle, 10 Hz test; bag size, extrapolated to 24 h.

    python bench/procedures.py --seeds 10 [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.cli.common import procedure_overrides
from hydraulic_loading.core.fatigue import detect_reversals, rainflow_cycles
from hydraulic_loading.core.loop import RigLoop
from hydraulic_loading.progress import Progress
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario, pre_test_zero, rig_profile
from hydraulic_loading.series import row, to_series

ZERO = 1.0
FREQ = 10.0
RAMP = 0.5
SKIP, REF = 10, 50
DROP = f"""
name: stiffness drop
max_duration: 60.0
stiffness_reference: {{skip: {SKIP}, cycles: {REF}}}
parameters: {{safety.stiffness_drop_pct: 40.0}}
end: [{{stiffness_drop_pct: 10.0, action: stop}}]
steps:
  - {{ramp: {{level: 600.0, duration: {RAMP}}}}}
  - {{cycles: {{mean: 600.0, amplitude: 200.0, frequency: {FREQ}}}}}
"""


def _procedure(text: str) -> str:
    path = Path(tempfile.mkdtemp()) / "p.yaml"
    path.write_text(text)
    return str(path)


def _config(text: str, extra: dict[str, Any], profile: dict[str, Any]) -> Any:
    over = {**profile, **procedure_overrides(_procedure(text), {}), **extra}
    over = pre_test_zero("constant_force", over, ZERO)
    return load_scenario("constant_force", over)[0]


def stiffness_case(job: tuple[int, bool]) -> dict[str, Any]:
    """One seed: the cycle the test ended at against the cycle where the true per-cycle stiffness fell 10 %."""
    seed, degrade = job
    extra = {"plant.seed": seed, "duration": 60.0 if degrade else 40.0}
    if degrade:  # K_1 falls from 1e5 N/m from 10 s of the programme: K_m 10 % down after ~32 s of it
        extra.update({"plant.stiffness_degradation_start": 10.0, "plant.stiffness_degradation_rate": 1.0e3})
    config = _config(DROP, extra, rig_profile("realistic", "realistic"))
    r = simulate(config)
    p = r.extra["procedure"]
    t, k = r.series["time"], r.series["stiffness_true"]
    t0 = ZERO + RAMP
    n = int(np.ceil((t[-1] - t0) * FREQ - 1e-6))  # the cycle the test ended in counts, to its last sample
    means = np.array([k[(t >= t0 + c / FREQ) & (t < t0 + (c + 1) / FREQ)].mean() for c in range(n)])
    ref = means[SKIP:SKIP + REF].mean()
    below = np.flatnonzero(means <= 0.9 * ref)
    true_cycle = int(below[0]) + 1 if below.size else None
    return {"seed": seed, "degrade": degrade, "ended": p["ended"], "end_cycle": p["cycles"],
            "true_cycle": true_cycle, "trips": [tr["source"] for tr in r.extra["trips"] if tr["action"] != "indicate"]}


def interlock_case(seed: int) -> dict[str, Any]:
    """200 programmed cycles with a supervisor hold for 0.5 s in the middle and a reset: the rainflow of the measured
    force counts 200 cycles of the programmed range, the procedure 200."""
    text = """
steps:
  - {ramp: {level: 600.0, duration: 0.5}}
  - {cycles: {mean: 600.0, amplitude: 200.0, frequency: 10.0, count: 200}}
  - {ramp: {level: 0.0, duration: 0.5}}
"""
    config = _config(text, {"plant.seed": seed, "duration": 40.0}, rig_profile("realistic", "realistic"))
    loop = RigLoop(config)
    rows = []
    dt = config.run.control_period
    hold_at, reset_at = round((ZERO + 10.03) / dt), round((ZERO + 10.53) / dt)
    for k in range(config.run.steps):
        if k == hold_at:
            loop.safety.trip(k * dt, "operator hold", 0.0, 0.0, "hold", loop.safety.cycles_at(k * dt), "bench")
        if k == reset_at:
            loop.safety.reset()
            loop.outer.set_action("none", k * dt, config.safety.unload_rate)
        rows.append(row(loop.step()))
        if loop.finished or loop.stopped:
            break
    s = to_series(rows)
    noise = float(loop.outer.tare.sigma)
    cycles = rainflow_cycles([v.value for v in detect_reversals(s["time"], s["force"], 12 * noise)])
    # the block's 200 cycles of 400 N: 199 between its peaks and valleys, 1 paired with the test's 0 -> 800 N -> 0
    full = sum(c.count for c in cycles if c.range > 300.0)
    status = loop.outer.spectrum.status()  # type: ignore[attr-defined]
    return {"seed": seed, "rainflow_cycles_over_300n": full, "procedure_cycles": status["cycles"],
            "ended": status["ended"]}


def speed_and_size() -> dict[str, Any]:
    """Offline speed of a cycling procedure and its bag's size per second, extrapolated."""
    text = "max_duration: 10.0\nsteps:\n  - {ramp: {level: 600.0, duration: 0.5}}\n" \
           "  - {cycles: {mean: 600.0, amplitude: 200.0, frequency: 10.0}}\n"
    out: dict[str, Any] = {}
    for period, extra in ((2e-4, {}), (1e-3, {"inner.law": "classical"})):
        config = _config(text, {"control_period": period, **extra}, rig_profile("realistic", "realistic"))
        t0 = time.perf_counter()
        r = simulate(config)
        wall = time.perf_counter() - t0
        rtf = r.ran_s / wall
        out[f"{period * 1e3:g} ms"] = {"real_time_factor": rtf, "hours_for_100k_cycles_at_10hz": 1e4 / rtf / 3600}
        if period == 1e-3:
            from hydraulic_loading.bags.offline_bag import write_run

            with tempfile.TemporaryDirectory() as d:
                bag = write_run(r, Path(d))
                size = sum(f.stat().st_size for f in Path(bag).rglob("*") if f.is_file())
            out["bag_bytes_per_s_at_1khz"] = size / r.ran_s
            out["bag_gb_per_24h_at_1khz"] = size / r.ran_s * 86400 / 1e9
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    jobs = [(s, d) for d in (True, False) for s in range(args.seeds)]
    bar = Progress("procedures", enabled=None if not args.json else False)
    with ProcessPoolExecutor(args.jobs) as pool:
        drops = []
        for i, res in enumerate(pool.map(stiffness_case, jobs)):
            drops.append(res)
            bar.update(i + 1, len(jobs) + 3)
        inter = list(pool.map(interlock_case, range(2)))
    speed = speed_and_size()
    bar.close()
    out = {"stiffness_drop": drops, "interlock": inter, "speed": speed}
    if args.json:
        print(json.dumps(out, indent=1))
        return 0
    ok = [d for d in drops if d["degrade"]]
    errs = [abs(d["end_cycle"] - d["true_cycle"]) / d["true_cycle"] * 100 for d in ok if d["true_cycle"]]
    false = [d for d in drops if not d["degrade"] and d["ended"] is not None]
    print(f"stiffness drop: end within 1 % of the true cycle over {len(ok)} seeds   measured: worst "
          f"{max(errs):.2f} % (cycles {[(d['end_cycle'], d['true_cycle']) for d in ok]})")
    print(f"stiffness drop: no false end in {len(drops) - len(ok)} seeds without degradation   measured: "
          f"{len(false)} false ends; trips {sorted({t for d in drops for t in d['trips']})}")
    for r in inter:
        print(f"interlock hold + reset mid-block: rainflow = programmed (200)   measured seed {r['seed']}: "
              f"{r['rainflow_cycles_over_300n']:g} rainflow cycles over 300 N, {r['procedure_cycles']:g} programmed, "
              f"{r['ended']}")
    for k, v in speed.items():
        if isinstance(v, dict):
            print(f"offline speed at {k}: 100 000 cycles at 10 Hz in <= 10 min   measured: {v['real_time_factor']:.2f}x "
                  f"real time, {v['hours_for_100k_cycles_at_10hz']:.1f} h")
    print(f"bag size: 24 h at 1 kHz <= 2 GB   measured: {speed['bag_gb_per_24h_at_1khz']:.1f} GB "
          f"({speed['bag_bytes_per_s_at_1khz'] / 1e3:.0f} kB/s, every topic at full rate)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
