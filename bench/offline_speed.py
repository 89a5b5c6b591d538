"""Offline runner speed: wall time per simulated second and real-time factor, side by side (issue 15).

Runs `constant_force` for 10 s at control periods 0.1, 0.2 and 0.3 ms (0.5 ms is beyond the
measured stability limit of 0.34 ms with the paper's gains, see README), interleaved so machine
noise hits all alike, best of N repeats. Also times, at 0.2 ms: the control step without recording;
the step without the safety supervisor (what the protections cost); and ``reference_loop`` — the same
step as one function over local floats, checked to give the same forces as the core before it is timed.
Prints the issue's goals next to the measurements. Not a test: prints a table (or --json).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from reference_loop import reference_run  # bench/, beside this file

from hydraulic_loading.core.loop import RigLoop
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario


def bare_loop(config, supervised: bool = True) -> float:
    """Wall time of ``RigLoop.step`` over the run; ``supervised=False`` replaces the safety supervisor's
    per-sample checks by no-ops (for the measurement only: they never act in this run)."""
    loop = RigLoop(config)
    if not supervised:
        sup = loop.safety
        sup.step = lambda dt, s: sup.action  # type: ignore[method-assign]
        sup.sample_ok = lambda *a, **k: True  # type: ignore[method-assign]
    n = config.run.steps
    t0 = time.perf_counter()
    for _ in range(n):
        loop.step()
    return time.perf_counter() - t0


def calls_per_step(config, steps: int = 2000) -> tuple[float, float]:
    """Python function calls per step (cProfile's count, builtins included): (core, reference loop)."""
    import cProfile
    import pstats

    def count(fn) -> float:
        prof = cProfile.Profile()
        prof.enable()
        fn()
        prof.disable()
        return pstats.Stats(prof).total_calls / steps

    loop = RigLoop(config)
    core = count(lambda: [loop.step() for _ in range(steps)])
    ref = count(lambda: reference_run(config, steps))
    return core, ref


def check_reference(config, steps: int = 5000) -> float:
    """Largest |F_1 reference - F_1 core| over ``steps`` samples (the reference must be the same step)."""
    ref, _ = reference_run(config, steps)
    loop = RigLoop(config)
    return max(abs(a - loop.step().truth.force) for a in ref)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    periods = (1e-4, 2e-4, 3e-4)
    best: dict[tuple[str, float], float] = {}
    ref_cfg, _ = load_scenario("constant_force", {"duration": args.duration, "control_period": 2e-4})
    mismatch = check_reference(ref_cfg)
    if mismatch > 1e-9:
        print(f"reference loop differs from the core by {mismatch:.3g} N: it is not the same step", file=sys.stderr)
        return 1

    def keep(what: str, ts: float, wall: float) -> None:
        best[(what, ts)] = min(best.get((what, ts), 1e9), wall)

    for _ in range(args.repeats):
        for ts in periods:
            cfg, _ = load_scenario("constant_force", {"duration": args.duration, "control_period": ts})
            keep("simulate", ts, simulate(cfg).wall_time_s)
            keep("step only", ts, bare_loop(cfg))
        keep("no supervisor", 2e-4, bare_loop(ref_cfg, supervised=False))
        keep("reference", 2e-4, reference_run(ref_cfg)[1])
    rows = []
    for (what, ts), wall in sorted(best.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        rows.append({
            "what": what, "control_period_ms": ts * 1e3, "wall_s": wall,
            "wall_per_sim_s": wall / args.duration, "real_time_factor": args.duration / wall,
            "us_per_step": wall / (args.duration / ts) * 1e6,
            "step_rate_vs_simulate_0.2ms": (best[("simulate", 2e-4)] / (args.duration / 2e-4)) / (wall / (args.duration / ts)),
        })
    sim, ref = best[("simulate", 2e-4)], best[("reference", 2e-4)]
    core_calls, ref_calls = calls_per_step(ref_cfg)
    goals = [
        {"goal": "simulate >= 30x real time at 0.2 ms", "measured": args.duration / sim,
         "met": args.duration / sim >= 30.0},
        {"goal": "simulate within 1.3x of the reference loop", "measured": sim / ref, "met": sim / ref <= 1.3},
        {"goal": "(the reference loop itself, real-time factor)", "measured": args.duration / ref, "met": None},
    ]
    if args.json:
        print(json.dumps({"rows": rows, "goals": goals, "reference_mismatch_n": mismatch,
                          "python_calls_per_step": {"core": core_calls, "reference": ref_calls}}))
        return 0
    print(f"{'what':<13} {'Ts ms':>6} {'wall/sim-s':>11} {'RTF':>7} {'us/step':>8} {'step rate vs simulate@0.2':>26}")
    for r in rows:
        print(f"{r['what']:<13} {r['control_period_ms']:>6.2f} {r['wall_per_sim_s']:>11.4f} {r['real_time_factor']:>7.1f} "
              f"{r['us_per_step']:>8.2f} {r['step_rate_vs_simulate_0.2ms']:>26.2f}")
    print(f"\nreference loop == core: largest force difference {mismatch:.3g} N over 5 000 samples")
    print(f"Python calls per step (cProfile, builtins included): core {core_calls:.0f}, reference loop {ref_calls:.0f}")
    for g in goals:
        met = "" if g["met"] is None else ("  met" if g["met"] else "  NOT met")
        print(f"{g['goal']:<46} {g['measured']:6.2f}{met}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
