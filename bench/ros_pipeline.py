"""Node-graph throughput, side by side in one run: lockstep separate vs composed vs offline, and realtime pacing.

- lockstep: steps per second of the graph (measured by the simulator from its first to its last
  sample) with the run tool's recording collector attached, and the real-time factor at 0.2 ms; then
  recorded into a bag as `run` records (composed: the recorder in the rig's process), then with nothing
  outside the graph (composed: every message delivered in-process but the valve command);
- offline runner on the same scenario for reference;
- realtime: the fastest control rate with under 1 % deadline misses, with p50/p99 loop latency
  (sample published -> valve command back). The bench's plant keeps the wall clock: the rate held is that of the
  samples its timer published (a late tick skips the samples it passed). Gains and observer bandwidth are scaled with the
  period (l0 = k_i = 1000 x 0.25 ms / T_s) so every period stays inside its stability limit.
Not a test: prints a table (or --json). Run on an idle machine.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.runs.graph import run_on_graph
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario


def lockstep(duration: float) -> list[dict]:
    over = {"duration": duration}
    config, path = load_scenario("constant_force", over)
    rows = []
    off = simulate(config)
    n = round(duration / config.run.control_period)
    rows.append({"mode": "offline runner", "steps_per_s": n / off.wall_time_s, "rtf_at_0.2ms": n / off.wall_time_s * 2e-4})
    for composed in (False, True):
        r = run_on_graph(config, path, over, "lockstep", composed, None)
        sps = r.extra["steps_per_second"]
        rows.append({"mode": "lockstep " + ("composed" if composed else "separate processes"),
                     "steps_per_s": sps, "rtf_at_0.2ms": sps * 2e-4})
    for composed in (False, True):  # recorded as `run` records (composed: the recorder in the rig's process)
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            r = run_on_graph(config, path, over, "lockstep", composed, Path(tmp) / "run", record=True)
        rows.append({"mode": "lockstep " + ("composed" if composed else "separate") + ", recorded",
                     "steps_per_s": r.extra["steps_per_second"], "rtf_at_0.2ms": r.extra["steps_per_second"] * 2e-4})
    for composed in (False, True):
        sps = bare(path, duration, composed)
        rows.append({"mode": ("lockstep composed" if composed else "lockstep separate") + ", nothing outside",
                     "steps_per_s": sps, "rtf_at_0.2ms": sps * 2e-4})
    base = rows[0]["steps_per_s"]
    for row in rows:
        row["vs_offline"] = row["steps_per_s"] / base
    return rows


def bare(path: Path, duration: float, composed: bool) -> float:
    """Steps per second with no subscriber outside the graph's processes (no collector, no recorder): what the
    transport costs the loop itself (composed: in-process delivery; only the valve command and /clock use DDS)."""
    import re
    import tempfile
    import time

    from hydraulic_loading.runs.launch import reserved_domain, ros_env, start_graph, supervise

    with reserved_domain() as domain, tempfile.TemporaryDirectory() as tmp:
        graph = start_graph(path, {"duration": duration, "use_sim_time": True}, ros_env(domain), Path(tmp), composed)
        try:
            supervise(graph, lambda: time.sleep(0.05), 300.0, "composed" if composed else "bench_simulator", lambda: None)
        finally:
            graph.stop()
        for log in Path(tmp).glob("*.log"):
            m = re.search(r"run complete: \d+ steps in [0-9.]+ s \((\d+) steps/s\)", log.read_text())
            if m:
                return float(m.group(1))
    return float("nan")


def realtime(periods: list[float], duration: float, composed: bool) -> list[dict]:
    rows = []
    for ts in periods:
        g = 1000.0 * 0.25e-3 / ts
        over = {"duration": duration, "control_period": ts, "observer.bandwidth": g,
                "inner.k_1": g, "inner.k_2": g, "inner.k_3": 1.5 * g,
                "safety.enforce": False}  # measure the pacing, do not let the limits end the runs
        config, path = load_scenario("constant_force", over)
        n = round(duration / ts)
        try:
            r = run_on_graph(config, path, over, "realtime", composed, None)
        except Exception as exc:
            rows.append({"control_period_ms": ts * 1e3, "rate_hz": 1 / ts, "composed": composed, "miss_pct": float("nan"),
                         "latency_p50_ms": float("nan"), "latency_p99_ms": float("nan"), "error": str(exc).splitlines()[0]})
            continue
        rows.append({"control_period_ms": ts * 1e3, "rate_hz": 1 / ts, "composed": composed,
                     # the plant keeps the wall clock; a late tick of the bench skips samples: the rate held is
                     # that of the samples published and answered
                     "achieved_hz": (n - r.extra["samples_skipped"]) / duration, "skipped": r.extra["samples_skipped"],
                     "miss_pct": 100.0 * r.extra["deadline_misses"] / n,
                     "latency_p50_ms": r.extra["latency_p50_s"] * 1e3, "latency_p99_ms": r.extra["latency_p99_s"] * 1e3})
    return rows


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=1.0, help="lockstep sim seconds per run")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    lock = lockstep(args.duration)
    rt = realtime([0.5e-3, 1e-3, 2e-3, 5e-3, 10e-3], 2.0, composed=False) + realtime([0.5e-3, 1e-3, 2e-3, 5e-3], 2.0, composed=True)
    best = {c: min((r["control_period_ms"] for r in rt if r["composed"] == c and r["miss_pct"] < 1.0
                    and r.get("achieved_hz", 0.0) >= 0.98 * r["rate_hz"]), default=None)
            for c in (False, True)}
    goals = issue_goals(lock, rt)
    if args.json:
        print(json.dumps({"lockstep": lock, "realtime": rt, "fastest_realtime_ms": best, "goals": goals}))
        return 0
    print(f"{'lockstep mode':<30} {'steps/s':>9} {'RTF@0.2ms':>10} {'vs offline':>11}")
    for r in lock:
        print(f"{r['mode']:<30} {r['steps_per_s']:>9.0f} {r['rtf_at_0.2ms']:>10.3f} {r['vs_offline']:>11.3f}")
    for r in rt:
        if "error" in r:
            print(f"realtime {r['control_period_ms']} ms: {r['error']}")
    print(f"\n{'realtime':<10} {'Ts ms':>6} {'rate Hz':>8} {'held Hz':>8} {'misses %':>9} {'p50 ms':>7} {'p99 ms':>7}")
    for r in rt:
        print(f"{'composed' if r['composed'] else 'separate':<10} {r['control_period_ms']:>6.2f} {r['rate_hz']:>8.0f} "
              f"{r.get('achieved_hz', float('nan')):>8.0f} {r['miss_pct']:>9.2f} {r['latency_p50_ms']:>7.3f} "
              f"{r['latency_p99_ms']:>7.3f}")
    for c, ms in best.items():
        print(f"fastest realtime rate held (>= 98 %) with < 1 % misses ({'composed' if c else 'separate'}): "
              + (f"{1e3 / ms:.0f} Hz ({ms:g} ms)" if ms else "none of those tried"))
    print("\nissue 15 goals (this run):")
    for g in goals:
        print(f"  {g['goal']:<62} {g['measured']:<34} {'met' if g['met'] else 'NOT met'}")
    return 0


def issue_goals(lock: list[dict], rt: list[dict]) -> list[dict]:
    """The issue's graph goals next to this run's measurements."""
    by = {r["mode"]: r["steps_per_s"] for r in lock}
    rec, sep_rec, sep_bare = (by["lockstep composed, recorded"], by["lockstep separate, recorded"],
                              by["lockstep separate, nothing outside"])
    k = next((r for r in rt if r["composed"] and r["control_period_ms"] == 1.0), None)
    held = k is not None and "error" not in k and k.get("achieved_hz", 0.0) >= 0.98 * k["rate_hz"]
    rt_ok = held and k["miss_pct"] < 0.1 and k["latency_p99_ms"] < k["control_period_ms"]
    rt_text = (f"{k.get('achieved_hz', float('nan')):.0f} Hz held, {k['miss_pct']:.2f} % misses, p99 "
               f"{k['latency_p99_ms']:.2f} ms" if k is not None and "error" not in k else "no run")
    return [
        {"goal": "composed lockstep with recording >= 5 000 steps/s", "measured": f"{rec:.0f} steps/s", "met": rec >= 5000},
        {"goal": "separate processes >= 1 500 steps/s (recorded / nothing outside)",
         "measured": f"{sep_rec:.0f} / {sep_bare:.0f} steps/s", "met": sep_rec >= 1500},
        {"goal": "composed realtime 1 kHz, < 0.1 % misses, p99 latency < 1 ms", "measured": rt_text, "met": rt_ok},
    ]


if __name__ == "__main__":
    sys.exit(main())
