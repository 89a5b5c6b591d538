"""The scheduled law's measured trade-offs, as a table and a plot (resource/readme/tradeoffs.png).

1. integral bandwidth (outer.scheduled.integral_bandwidth): constant-force contact overshoot vs sine error,
   with the load programme fed forward and with the reference streamed live;
2. command-filter bandwidth (inner.command_filter_bandwidth): sine error of the paper's fixed law,
   of the scheduled law with and without feed-forward, and the recovery time after the stiffness change.
Offline runner, the paper's scenarios. Not a test.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from hydraulic_loading.runs.offline import simulate  # noqa: E402
from hydraulic_loading.scenarios import ScenarioError, load_scenario  # noqa: E402

REFUSED: list[str] = []


class _Refused(dict):
    """The metrics of a setting the stability check refuses: NaN (a gap in the plot, 'nan' in the table)."""

    def __missing__(self, key: str) -> float:
        return math.nan


def headline(case: str, **over: object) -> dict:
    try:
        config, _ = load_scenario(case, dict(over))
    except ScenarioError as exc:  # e.g. a force integral the command filter cannot carry (core.validation.stability)
        REFUSED.append(f"{case} {over}: {exc}")
        return _Refused()
    return simulate(config).metrics["headline"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plot", default=str(ROOT / "resource" / "readme" / "tradeoffs.png"))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    ib_values = [10.0, 30.0, 100.0, 200.0, 400.0]
    ib = []
    for v in ib_values:
        ib.append({
            "integral_bandwidth": v,
            "contact_overshoot_n": headline("constant_force", **{"outer.scheduled.integral_bandwidth": v})["peak_contact_overshoot_n"],
            "sine_max_known_n": headline("sine", **{"outer.scheduled.integral_bandwidth": v})["max_error_n"],
            "sine_max_live_n": headline(
                "sine", **{"outer.scheduled.integral_bandwidth": v, "outer.reference_feedforward": False})["max_error_n"],
        })
    fb_values = [150.0, 300.0, 600.0, 1200.0]
    fb = []
    for v in fb_values:
        key = "inner.command_filter_bandwidth"
        fb.append({
            "filter_bandwidth": v,
            "sine_max_fixed_n": headline("sine", **{key: v, "outer.damping_mode": "fixed"})["max_error_n"],
            "sine_max_scheduled_n": headline("sine", **{key: v})["max_error_n"],
            "sine_max_scheduled_live_n": headline("sine", **{key: v, "outer.reference_feedforward": False})["max_error_n"],
            "recovery_s": headline("stiffness_change", **{key: v})["settling_time_s"],
        })
    if args.json:
        def strict(rows: list[dict]) -> list[dict]:  # NaN (refused) as null: strict JSON
            return [{k: None if isinstance(v, float) and math.isnan(v) else v for k, v in r.items()} for r in rows]

        print(json.dumps({"integral": strict(ib), "filter": strict(fb), "refused": REFUSED}))
    else:
        print(f"{'integral bw':>11} {'contact overshoot N':>20} {'sine max (known) N':>19} {'sine max (live) N':>18}")
        for r in ib:
            print(f"{r['integral_bandwidth']:>11g} {r['contact_overshoot_n']:>20.3f} {r['sine_max_known_n']:>19.4f} "
                  f"{r['sine_max_live_n']:>18.3f}")
        print(f"\n{'filter bw':>9} {'sine fixed N':>13} {'sine sched N':>13} {'sine sched live N':>18} {'4.2 recovery s':>15}")
        for r in fb:
            print(f"{r['filter_bandwidth']:>9g} {r['sine_max_fixed_n']:>13.3f} {r['sine_max_scheduled_n']:>13.4f} "
                  f"{r['sine_max_scheduled_live_n']:>18.3f} {r['recovery_s']:>15.4f}")
        for line in REFUSED:
            print(f"refused (nan above): {line}")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.5))
    a.loglog([r["integral_bandwidth"] for r in ib], [r["contact_overshoot_n"] for r in ib], "o-", label="contact overshoot (4.1)")
    a.loglog([r["integral_bandwidth"] for r in ib], [r["sine_max_known_n"] for r in ib], "s-", label="sine max error, programme known")
    a.loglog([r["integral_bandwidth"] for r in ib], [r["sine_max_live_n"] for r in ib], "^-", label="sine max error, streamed live")
    a.axvline(100.0, color="k", ls=":", lw=1)
    a.set_xlabel("integral bandwidth (rad/s)")
    a.set_ylabel("N")
    a.set_title("scheduled law: integral bandwidth")
    a.legend(fontsize=8)
    b.loglog([r["filter_bandwidth"] for r in fb], [r["sine_max_fixed_n"] for r in fb], "o-", label="sine max error, paper fixed law")
    fbw = [r["filter_bandwidth"] for r in fb]
    b.loglog(fbw, [r["sine_max_scheduled_live_n"] for r in fb], "^-", label="sine max error, scheduled live")
    b.loglog(fbw, [r["sine_max_scheduled_n"] for r in fb], "s-", label="sine max error, scheduled known")
    b2 = b.twinx()
    b2.plot(fbw, [r["recovery_s"] * 1e3 for r in fb], "d--", color="C3", label="4.2 recovery (ms, right)")
    b2.set_ylabel("recovery after stiffness change (ms)")
    b.axvline(600.0, color="k", ls=":", lw=1)
    b.set_xlabel("command filter bandwidth (rad/s)")
    b.set_ylabel("N")
    b.set_title("command filter bandwidth")
    lines = b.get_legend_handles_labels()[0] + b2.get_legend_handles_labels()[0]
    b.legend(lines, [ln.get_label() for ln in lines], fontsize=8)
    fig.tight_layout()
    fig.savefig(args.plot, dpi=100)
    if not args.json:
        print(f"\nplot: {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
