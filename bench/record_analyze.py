"""Recorder throughput and analyze speed, side by side in one run.

- recorder: a recorded lockstep graph run (separate processes and composed); messages and bytes
  per second the recorder took in, and whether any sample was lost (counts vs published);
- analyze: time to analyse the bag of a 10 s offline run at 0.2 ms (the offline bag writer makes
  it), per million messages, and split into reading and metrics.
Not a test: prints a table (or --json).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from hydraulic_loading.analysis.analyze import analyze_bag
from hydraulic_loading.bags.offline_bag import write_run
from hydraulic_loading.bags.reader import open_bag
from hydraulic_loading.runs.graph import run_on_graph
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=2.0, help="sim seconds of each recorded graph run")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for composed in (False, True):
            over = {"duration": args.duration}
            config, path = load_scenario("constant_force", over)
            out = Path(tmp) / f"rec_{composed}"
            out.mkdir()
            res = run_on_graph(config, path, over, "lockstep", composed, out, record=True)
            bag = Path(res.extra["bag"])
            contents = open_bag(bag)
            n_msgs = sum(len(v) for v in contents.raw.values())
            n_bytes = sum(len(r) for v in contents.raw.values() for r in v)
            wall = round(args.duration / config.run.control_period) / res.extra["steps_per_second"]
            rows.append({"what": "recorder, " + ("composed" if composed else "separate"), "messages": n_msgs,
                         "messages_per_s": n_msgs / wall, "bytes_per_s": n_bytes / wall,
                         "samples_lost": res.extra["samples_lost"], "graph_steps_per_s": res.extra["steps_per_second"]})
        config, _ = load_scenario("constant_force")
        bag = write_run(simulate(config), Path(tmp) / "offline")
        t0 = time.perf_counter()
        contents = open_bag(bag)
        t_read = time.perf_counter() - t0
        n_msgs = sum(len(v) for v in contents.raw.values())
        t0 = time.perf_counter()
        analyze_bag(bag)
        t_all = time.perf_counter() - t0
        rows.append({"what": "analyze 10 s @ 0.2 ms", "messages": n_msgs, "seconds": t_all, "read_seconds": t_read,
                     "seconds_per_million": t_all / n_msgs * 1e6})
    if args.json:
        print(json.dumps(rows))
        return 0
    for r in rows:
        if "messages_per_s" in r:
            print(f"{r['what']:<28} {r['messages']:>8} msgs  {r['messages_per_s']:>8.0f} msg/s  {r['bytes_per_s'] / 1e6:>6.2f} MB/s  "
                  f"lost {r['samples_lost']}  (graph {r['graph_steps_per_s']:.0f} steps/s)")
        else:
            print(f"{r['what']:<28} {r['messages']:>8} msgs  {r['seconds']:.2f} s (read {r['read_seconds']:.2f} s)  "
                  f"{r['seconds_per_million']:.2f} s per million messages")
    return 0


if __name__ == "__main__":
    sys.exit(main())
