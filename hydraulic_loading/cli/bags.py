"""analyze, compare and bag: what a recorded run says, and bag repair."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..jsonio import dumps


def _report_dir(bag: Path, suffix: str) -> Path:
    return bag.parent / f"{bag.name}_{suffix}"


def cmd_analyze(args: argparse.Namespace) -> int:
    from ..analysis.analyze import analyze_bag, write_report
    from ..core.analysis.fatigue import BasquinCurve
    from ..tables import run_table
    from .common import CliError

    try:
        curve = BasquinCurve.parse(args.sn_curve) if args.sn_curve else None
    except ValueError as exc:
        raise CliError(f"--sn-curve: {exc}") from None
    bag = Path(args.bag)
    result = analyze_bag(bag, curve)
    out = Path(args.out) if args.out else _report_dir(bag, "report")
    report = write_report(result, out)
    s = result["summary"]
    s["report"] = str(report)
    if args.json:
        print(dumps(s))
        return 0
    for w in s.get("warnings", []):
        print(f"warning: {w}", file=sys.stderr)
    s.setdefault("wall_time_s", s["analyze_time_s"])
    s.setdefault("real_time_factor", None)
    print(run_table(s))
    loss = s["loss"]
    if loss["samples_lost"] or s["duration_s"] < s["planned_duration_s"] - 1e-9:
        print(f"\nthe bag covers {s['duration_s']:.3f} s of the planned {s['planned_duration_s']:g} s "
              f"({loss['samples_complete']} complete samples, {loss['samples_lost']} incomplete): metrics cover that part")
    print(f"\nreport: {report}")
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    from ..analysis.compare import compare_bags, compare_markdown, write_comparison

    paths = [Path(b) for b in args.bags]
    cmp = compare_bags(paths)
    out = Path(args.out) if args.out else _report_dir(paths[0], "compare")
    report = write_comparison(cmp, out)
    if args.json:
        print(dumps({**{k: v for k, v in cmp.items() if k != "_results"}, "report": str(report)}))
    else:
        print(compare_markdown(cmp))
        print(f"\nreport: {report}")
    return 0


def cmd_bag_recover(args: argparse.Namespace) -> int:
    from ..bags.finalize import recover

    res = recover(Path(args.path), Path(args.out) if args.out else None)
    info = {"bag": str(res.bag), "messages": res.messages, "truncated": res.truncated,
            "last_time_s": res.end_time_ns * 1e-9, "counts": res.counts}
    if args.json:
        print(dumps(info))
    else:
        state = "cut short or damaged file (every complete record kept)" if res.truncated else "complete file"
        print(f"recovered {res.messages} messages up to t = {info['last_time_s']:.4f} s from a {state}: {res.bag}")
    return 0


def cmd_bag_params(args: argparse.Namespace) -> int:
    from ..bags.replay import params_file_of

    text, n_changes = params_file_of(Path(args.bag))
    if args.out:
        Path(args.out).write_text(text)
        note = f" ({n_changes} live change(s) listed in its header, not replayed)" if n_changes else ""
        print(f"wrote {args.out}{note}; re-simulate: hydraulic-loading simulate {args.out}", file=sys.stderr)
    else:
        print(text, end="")
    return 0
