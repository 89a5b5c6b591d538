"""The `topics` bridge (issue 29): the realtime controller with ``hardware:=topics`` and bench_simulator started alone
as the driver in another process (``pacing:=realtime``, the plant on the wall clock, ``start_on:=controller``), R1
sensors + the 150 Hz valve, a 1 s pre-test zero, beside CPU hogs. Prints, per period, the driver's view (its
samples' round trip to the valve command, the ticks it found no command for, the samples its own late timer
skipped) and the loop's (ticks, misses, skipped samples, how the run ended), against the goal: >= 1 kHz with
< 0.1 % misses and p99 sample -> command latency <= 0.5 ms. Not a test.

    python bench/topics_bridge.py                       # 1 ms, constant_force, 5 s, two hogs
    python bench/topics_bridge.py --periods 0.001,0.002 --hogs 0 --json
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hogs import cpu_hogs
from realtime import SLOW_GAINS

from hydraulic_loading.runs.launch import GraphError, die_with_parent, node_command, ros_env, write_overrides
from hydraulic_loading.runs.realtime import run_realtime_node
from hydraulic_loading.scenarios import ScenarioError, load_scenario, pre_test_zero, rig_profile

DRIVER_LINE = re.compile(r"run complete: (\d+) steps .* (\d+) deadline misses, (\d+) overruns, \d+ resends, \d+ stale "
                         r"commands, (\d+) skipped samples, sample -> command latency p50 (\d+) us, p99 (\d+) us")


def one(scenario: str, period: float, duration: float, driver_priority: int = 0) -> dict[str, Any]:
    over: dict[str, Any] = {**rig_profile("realistic", "realistic"), "duration": duration, "control_period": period}
    if period > 2e-4:
        over.update(SLOW_GAINS)
    over = pre_test_zero(scenario, over, 1.0, {})
    try:
        cfg, path = load_scenario(scenario, over)
    except ScenarioError as exc:
        return {"scenario": scenario, "period_s": period, "refused": str(exc)}
    with tempfile.TemporaryDirectory(prefix="hl-bench-topics-") as tmp:
        logs = Path(tmp) / "logs"
        logs.mkdir()
        driver: list[subprocess.Popen] = []

        def start_driver(domain: int) -> None:
            params = {**over, "pacing": "realtime", "start_on": "controller"}
            cmd = node_command("bench_simulator", path, write_overrides(params, logs / "driver"))
            if driver_priority > 0 and shutil.which("chrt"):  # as a rig's driver runs: SCHED_FIFO, where permitted
                cmd = ["chrt", "-f", str(driver_priority), *cmd]
            with (logs / "bench_simulator.log").open("w") as fh:
                driver.append(subprocess.Popen(cmd, env=ros_env(domain), stdout=fh, stderr=subprocess.STDOUT,
                                               stdin=subprocess.DEVNULL, preexec_fn=die_with_parent))

        (logs / "driver").mkdir()
        try:
            r = run_realtime_node(cfg, path, over, Path(tmp), hardware="topics", on_start=start_driver)
            s = r.summary()
            result: dict[str, Any] = {"realtime": s["realtime"], "trips": [(t["time"], t["source"], t["action"])
                                                                          for t in s["trips"]],
                                      "safety_action": s["safety_action"]}
        except GraphError as exc:
            result = {"failed": str(exc).splitlines()[0]}
        finally:
            for p in driver:
                try:
                    p.wait(timeout=15.0)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
        found = DRIVER_LINE.search((logs / "bench_simulator.log").read_text())
    if found:
        steps, misses, overruns, skipped, p50, p99 = (int(g) for g in found.groups())
        result["driver"] = {"steps": steps, "misses": misses, "overruns": overruns, "skipped": skipped,
                            "miss_pct": 100.0 * misses / max(steps - skipped, 1),
                            "latency_p50_s": p50 * 1e-6, "latency_p99_s": p99 * 1e-6}
    return {"scenario": scenario, "period_s": period, **result}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--duration", type=float, default=5.0, help="programme seconds of each run")
    ap.add_argument("--periods", default="0.001", help="comma-separated control periods in s")
    ap.add_argument("--scenarios", default="constant_force")
    ap.add_argument("--hogs", type=int, default=2, help="CPU hogs beside the runs (default 2)")
    ap.add_argument("--driver-priority", type=int, default=0, help="run the driver under chrt -f PRIORITY (0: not)")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    with cpu_hogs(a.hogs):
        rows = [one(sc, float(p), a.duration, a.driver_priority) for p in a.periods.split(",") for sc in a.scenarios.split(",")]
    if a.json:
        print(json.dumps(rows, default=str))
        return
    print(f"topics bridge: realtime_controller (hardware topics) + bench_simulator as the driver, R1 + 150 Hz, "
          f"1 s zero, {a.hogs} CPU hogs, driver "
          f"{'SCHED_FIFO ' + str(a.driver_priority) if a.driver_priority else 'at normal priority'}\n")
    print(f"{'scenario':<15} {'Ts ms':>6} | driver: {'miss %':>7} {'skipped':>8} {'lat p50 us':>10} {'lat p99 us':>10} | "
          f"loop: {'ticks':>6} {'skipped':>8} {'miss %':>7}  ended")
    for r in rows:
        head = f"{r['scenario']:<15} {r['period_s'] * 1e3:>6g} |"
        if "refused" in r or "failed" in r:
            print(f"{head} {r.get('refused') or r.get('failed')}")
            continue
        d, rt = r.get("driver", {}), r["realtime"]
        ended = rt.get("stop_reason") or "completed"
        print(f"{head}         {d.get('miss_pct', float('nan')):>7.2f} {d.get('skipped', -1):>8} "
              f"{d.get('latency_p50_s', float('nan')) * 1e6:>10.0f} {d.get('latency_p99_s', float('nan')) * 1e6:>10.0f} |"
              f"       {rt['ticks']:>6} {rt['skipped_samples']:>8} {rt['deadline_miss_pct'] or 0.0:>7.3f}  {ended}")
    ok = [r for r in rows if "driver" in r and r["period_s"] <= 1e-3 + 1e-12]
    met = bool(ok) and all(r["driver"]["miss_pct"] < 0.1 and r["driver"]["latency_p99_s"] <= 5e-4
                           and not r["realtime"].get("stop_reason") for r in ok)
    print(f"\ngoal (issue 29): {'met    ' if met else 'NOT MET'}  >= 1 kHz through the bridge, < 0.1 % misses, "
          "p99 sample -> command <= 0.5 ms, the run completed")


if __name__ == "__main__":
    main()
