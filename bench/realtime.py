"""Realtime report (issue 29): the realtime controller on the wall clock, beside two CPU hogs, against the goals.

Each run: the realtime_controller executable (its loop process with the simulated hardware, its ROS shell, the bag
written at the end: what `run --pacing realtime` runs), R1 sensors + the 150 Hz valve, a 1 s pre-test zero; then
the same configuration offline (lockstep), side by side. Prints ticks on time, deadline misses, skipped samples,
sample -> command latency and the read -> write cycle (p99), the run's metrics beside offline's, and a 50 ms
SIGSTOP of the loop process (detection, action, peak true force against the overload limit). Runs with
SCHED_FIFO where the OS permits (root / CAP_SYS_NICE). Not a test.

    python bench/realtime.py --duration 10            # 0.2 ms, constant_force and sine, two hogs
    python bench/realtime.py --duration 60 --periods 0.0002,0.0005,0.001 --json
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hogs import cpu_hogs

from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import ScenarioError, load_scenario, pre_test_zero, rig_profile

SLOW_GAINS = {"observer.bandwidth": 250.0, "inner.k_1": 250.0, "inner.k_2": 250.0, "inner.k_3": 375.0}  # issue 29's
METRICS = ("overshoot_pct", "settling_time_s", "steady_state_error_n", "max_error_n", "mean_error_n", "std_error_n")


def config_for(scenario: str, period: float, duration: float, seed: int = 0) -> Any:
    over: dict[str, Any] = {**rig_profile("realistic", "realistic"), "duration": duration,
                            "control_period": period, "plant.seed": seed}
    if period > 2e-4:
        over.update(SLOW_GAINS)
    over = pre_test_zero(scenario, over, 1.0, {})
    return load_scenario(scenario, over)[0]


def _stall_loop_process(log_dir: Path, stall: float, after: float) -> None:
    """SIGSTOP the loop process (its pid from the shell's log) for ``stall`` s, ``after`` s into the run."""
    import re
    import signal
    import time

    deadline = time.monotonic() + 60.0
    pid = None
    while pid is None and time.monotonic() < deadline:
        log = log_dir / "realtime_controller.log"
        found = re.search(r"loop process (\d+)", log.read_text()) if log.is_file() else None
        pid = int(found.group(1)) if found else None
        time.sleep(0.05)
    if pid is None:
        return
    time.sleep(after)
    os.kill(pid, signal.SIGSTOP)
    time.sleep(stall)
    os.kill(pid, signal.SIGCONT)


def one(scenario: str, period: float, duration: float, stall: float = 0.0) -> dict[str, Any]:
    import tempfile
    import threading

    from hydraulic_loading.runs.realtime import run_realtime_node
    from hydraulic_loading.scenarios import load_scenario as load

    try:
        cfg = config_for(scenario, period, duration)
    except ScenarioError as exc:
        return {"scenario": scenario, "period_s": period, "refused": str(exc)}
    over: dict[str, Any] = {**rig_profile("realistic", "realistic"), "duration": duration,
                            "control_period": period}
    over = pre_test_zero(scenario, over, 1.0, {})
    _, path = load(scenario, over)
    with tempfile.TemporaryDirectory(prefix="hl-bench-rt-") as tmp:
        if stall > 0.0:
            threading.Thread(target=_stall_loop_process, args=(Path(tmp) / "logs", stall, 3.5), daemon=True).start()
        r = run_realtime_node(cfg, path, over, Path(tmp))
    s = r.summary()
    rt = s["realtime"]
    try:
        off = simulate(cfg).summary()["headline"]
    except FloatingPointError as exc:
        off = {"diverged": str(exc)}
    peak = s.get("peak_true_force_n")
    return {"scenario": scenario, "period_s": period, "stall_s": stall, "realtime": rt, "headline": s["headline"],
            "offline": off, "trips": [(t["time"], t["source"], t["action"]) for t in s["trips"]],
            "safety_action": s["safety_action"], "peak_true_force_n": peak,
            "overload_limit_n": cfg.safety.contact_force_high}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--duration", type=float, default=10.0, help="programme seconds of each run (the goal: 60)")
    ap.add_argument("--periods", default="0.0002", help="comma-separated control periods in s")
    ap.add_argument("--scenarios", default="constant_force,sine")
    ap.add_argument("--hogs", type=int, default=2, help="CPU hogs beside the runs (default 2)")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    with cpu_hogs(a.hogs):
        rows = [one(sc, float(p), a.duration) for p in a.periods.split(",") for sc in a.scenarios.split(",")]
        rows.append(one("constant_force", 2e-4, 6.0, stall=0.05))
    if a.json:
        print(json.dumps(rows, default=str))
        return
    us = 1e6
    print(f"realtime controller, simulated hardware, R1 + 150 Hz valve, 1 s zero, {a.hogs} CPU hogs\n")
    print(f"{'scenario':<15} {'Ts ms':>6} {'stall':>6} {'on time %':>10} {'miss %':>7} {'skipped':>8} {'lat p99 us':>10} "
          f"{'cycle p99 us':>12} {'FIFO':>5}  action")
    for r in rows:
        if "refused" in r:
            print(f"{r['scenario']:<15} {r['period_s'] * 1e3:>6g}  refused: {r['refused']}")
            continue
        rt = r["realtime"]
        print(f"{r['scenario']:<15} {r['period_s'] * 1e3:>6g} {r['stall_s'] * 1e3:>5g}ms {rt['on_time_pct']:>10.3f} "
              f"{rt['deadline_miss_pct']:>7.3f} {rt['skipped_samples']:>8} {rt['latency_p99_s'] * us:>10.0f} "
              f"{rt['cycle_p99_s'] * us:>12.0f} {rt['sched_fifo']!s:>5}  {r['safety_action']}"
              + "".join(f"; {src} -> {act} at {t:.4f} s" for t, src, act in r["trips"]))
    print(f"\n{'scenario':<15} {'Ts ms':>6} " + " ".join(f"{m:>22}" for m in METRICS) + "   (realtime / offline)")
    for r in rows:
        if "refused" in r or r["stall_s"]:
            continue
        cells = []
        for m in METRICS:
            a_, b_ = r["headline"].get(m), r["offline"].get(m)
            cells.append(f"{'-' if a_ is None else f'{a_:.4g}'} / {'-' if b_ is None else f'{b_:.4g}'}".rjust(22))
        print(f"{r['scenario']:<15} {r['period_s'] * 1e3:>6g} " + " ".join(cells))
    for r in rows:
        if r.get("stall_s"):
            overrun = [t for t in r["trips"] if t[1] == "overrun"]
            print(f"\n50 ms SIGSTOP of the loop process: overrun trips {overrun}, latched {r['safety_action']}, peak true "
                  f"force {r['peak_true_force_n']:.1f} N (limit {r['overload_limit_n']:.0f} N)")
    ok = [r for r in rows if "refused" not in r and not r["stall_s"] and r["period_s"] <= 2.1e-4]
    goals = [("0.2 ms: >= 99.9 % of ticks on time", all(r["realtime"]["on_time_pct"] >= 99.9 for r in ok)),
             ("0.2 ms: deadline misses < 0.1 %", all(r["realtime"]["deadline_miss_pct"] < 0.1 for r in ok)),
             ("0.2 ms: p99 sample -> command latency <= 100 us", all(r["realtime"]["latency_p99_s"] <= 1e-4 for r in ok)),
             ("0.2 ms: p99 read -> write cycle <= 25 % of the period", all(r["realtime"]["cycle_p99_s"] <= 5e-5 for r in ok))]
    print("\ngoals (issue 29):")
    for text, met in goals:
        print(f"  {'met    ' if met else 'NOT MET'}  {text}")


if __name__ == "__main__":
    main()
