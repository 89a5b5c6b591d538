"""simulate, paper, realtime, run and sweep: running the rig offline, in real time and on the node graph."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..contract import Pacing
from ..jsonio import dumps
from ..runs.checkpoint import CHECKPOINT_NAME
from ..runs.graph import run_on_graph
from ..runs.launch import GraphError
from ..scenarios import pre_test_zero
from .common import CliError, _diverged, _load, _overrides, _prepare_out, _report, outcome_code, outcome_lines, realtime_lines


def cmd_simulate(args: argparse.Namespace) -> int:
    from ..progress import Progress
    from ..runs.offline import simulate

    config, _, _ = _load(args.scenario, args)
    resumed = _resumed(config, args.resume)
    out = _prepare_out(args.out)
    bar = Progress(f"simulate {config.run.scenario}", enabled=None if not args.json else False)
    procedure = config.spectrum.kind == "procedure"
    result = simulate(config, progress=bar.update, spectrum=resumed,
                      checkpoint=out / CHECKPOINT_NAME if out is not None and procedure else None)
    bar.close()
    summary = result.summary()
    _report(args, result, summary, out, outcome_lines(summary))
    return outcome_code(summary)


def _resumed(config: Any, resume: str | None) -> Any:
    """``--resume DIR``: the procedure restored from the checkpoint a run with ``--out DIR`` left (None without)."""
    if not resume:
        return None
    from pathlib import Path

    from ..core.control.procedure import build_programme
    from ..core.control.procedure.checkpoint import restore
    from ..runs.checkpoint import read_checkpoint

    if config.spectrum.kind != "procedure":
        raise CliError("--resume continues a test procedure: give the --procedure FILE it ran")
    runner = build_programme(config.spectrum)
    try:
        restore(runner, read_checkpoint(Path(resume)))  # type: ignore[arg-type]
    except (OSError, ValueError, KeyError) as exc:
        raise CliError(f"--resume {resume}: {exc}") from None
    return runner


def cmd_paper(args: argparse.Namespace) -> int:
    from .. import paper
    from ..core.params import PlantParams
    from ..paper import PAPER_RUNS, claim_verdicts, compare_case
    from ..progress import Progress
    from ..tables import paper_table

    out = _prepare_out(args.out)
    laws = list(PAPER_RUNS)
    bar = Progress("paper", enabled=None if not args.json else False)
    if getattr(args, "ros", False):
        if out is None:
            raise CliError("paper --ros needs --out DIR (each run is recorded as a bag there)")
        results = paper.run_paper_cases_on_graph(laws, _overrides(args), out, bar.update)
    else:
        results = paper.run_paper_cases(laws, _overrides(args), bar.update)
    bar.close()
    comparison = {
        case: compare_case(case, {law: r.metrics for law, r in by_law.items()}, PlantParams())
        for case, by_law in results.items()
    }
    report = None
    if out is not None:
        from ..analysis.paper_report import write_paper_report

        report = write_paper_report(results, comparison, laws, out, write_bags=not getattr(args, "ros", False))
    if args.json:
        print(dumps({"laws": laws, "cases": comparison, "claims": claim_verdicts(comparison),
                     "report": str(report) if report else None}))
    else:
        print(paper_table(comparison, laws))
        if report is not None:
            print(f"report: {report}")
    return 0


def cmd_realtime(args: argparse.Namespace, config: Any = None) -> int:
    """The realtime controller: the control stages in one fixed-rate loop on a hardware interface."""
    from ..hardware import HardwareError
    from ..runs.launch import GraphError
    from ..runs.realtime import run_realtime

    on_graph = config is not None  # from `run`: the realtime_controller executable on its own ROS domain
    if config is None:
        config, _, _ = _load(args.scenario, args)
    out = _prepare_out(args.out)
    try:
        if on_graph:
            from ..hardware import available
            from ..runs.realtime import run_realtime_node

            if args.hardware not in available():
                raise HardwareError(f"unknown hardware interface {args.hardware!r} (known: "
                                    f"{', '.join(sorted(available()))})")
            _, path, overrides = _load(args.scenario, args)

            def announce(domain: int) -> None:
                if not args.json:
                    print(f"running in ROS_DOMAIN_ID={domain} (tune live: ROS_DOMAIN_ID={domain} hydraulic-loading "
                          "param ... realtime_controller ...)", file=sys.stderr)

            result = run_realtime_node(config, path, overrides, out, args.hardware, args.domain_id, announce)
        else:
            result = run_realtime(config, args.hardware)
    except (HardwareError, GraphError) as exc:
        raise CliError(str(exc)) from None
    summary = result.summary()
    _report(args, None if on_graph else result, summary, out, realtime_lines(summary))
    code = _diverged(summary)
    if code == 0 and summary["realtime"]["stop_reason"]:
        print(f"hydraulic-loading: the run ended early: {summary['realtime']['stop_reason']}", file=sys.stderr)
        return 3
    if code == 0 and summary.get("safety_action") not in ("none", "indicate"):
        print(f"hydraulic-loading: the run completed under a latched safety action: {summary['safety_action']}",
              file=sys.stderr)
        return 5
    return code


def cmd_run(args: argparse.Namespace) -> int:
    from ..progress import Progress
    from ..tables import run_table

    config, path, overrides = _load(args.scenario, args)
    if args.pacing == Pacing.REALTIME.value and not args.graph:
        if args.resume:
            raise CliError("--resume: the realtime controller does not resume a procedure yet (run it in lockstep)")
        return cmd_realtime(args, config)
    if _resumed(config, args.resume) is not None:  # checked here: the impedance controller restores it at its start
        from pathlib import Path

        overrides = {**overrides, "resume_from": str(Path(args.resume).resolve() / CHECKPOINT_NAME)}
    out = _prepare_out(args.out)
    if out is not None and config.spectrum.kind == "procedure":
        overrides = {**overrides, "checkpoint_path": str(out.resolve() / CHECKPOINT_NAME)}
    bar = Progress(f"run {config.run.scenario}", enabled=None if not args.json else False)
    try:
        def announce(domain: int) -> None:
            if not args.json:
                print(f"running in ROS_DOMAIN_ID={domain} (tune live: ROS_DOMAIN_ID={domain} hydraulic-loading param ...)",
                      file=sys.stderr)

        result = run_on_graph(config, path, overrides, args.pacing, args.composed, out, bar.update,
                              args.domain_id, announce, record=not args.no_record)
    except GraphError as exc:
        raise CliError(str(exc)) from None
    finally:
        bar.close()
    summary = result.summary()
    if out is not None:
        (out / "metrics.json").write_text(dumps(summary, indent=1))
    if args.json:
        print(dumps(summary))
    else:
        print(run_table(summary))
        print("\n".join(outcome_lines(summary)))
        if summary.get("bag"):
            print(f"bag: {summary['bag']}")
        if summary.get("ended_early_at_s") is not None:
            print(f"the run ended early at t = {summary['ended_early_at_s']:.4f} s (a safety stop or a node "
                  "that left; see /diagnostics in the bag or the node logs)")
        print(f"graph: {'composed' if args.composed else 'separate processes'}, pacing {args.pacing}, "
              f"{summary['steps_per_second']:.0f} steps/s, {summary['deadline_misses']} deadline misses"
              + (f", {summary['overruns']} overruns (ticks more than a period late)" if args.pacing == "realtime" else ""))
    return outcome_code(summary)


def cmd_sweep(args: argparse.Namespace) -> int:
    """N offline runs over a grid and seeds on a process pool: one table, one JSON, one plot."""
    from ..progress import Progress
    from ..runs.sweep import METRICS, SweepError, parse_axis, plot, points, sweep
    from ..tables import fmt, grid

    try:
        axes = [parse_axis(a) for a in args.grid or []]
    except (SweepError, ValueError) as exc:
        raise CliError(str(exc)) from None
    base = _overrides(args)
    runs = [{**base, **p} for p in points(axes, args.seeds)]
    if args.pre_test_zero is not None:
        runs = [pre_test_zero(args.scenario, r, args.pre_test_zero) for r in runs]
    out = _prepare_out(args.out)
    bar = Progress(f"sweep {args.scenario}", enabled=None if not args.json else False)
    rows = sweep(args.scenario, runs, args.jobs, bar.update)
    bar.close()
    doc = {"scenario": args.scenario, "axes": {n: v for n, v in axes}, "seeds": args.seeds, "runs": rows}
    if out is not None:
        (out / "sweep.json").write_text(dumps(doc, indent=1))
        if axes:
            doc["plot"] = str(plot(rows, axes[0][0], out / "sweep.png"))
    if args.json:
        print(dumps(doc))
        return 0
    names = [n for n, _ in axes] + ["plant.seed"]
    shown = [m for m in METRICS if any(r[m] is not None for r in rows)]
    print(grid([*names, *shown, "trips"], [[fmt(r["overrides"][n]) for n in names] + [fmt(r[m]) for m in shown]
                                            + [", ".join(r["trips"]) or "-"] for r in rows]))
    if out is not None:
        print(f"\nwrote {out / 'sweep.json'}" + (f" and {doc['plot']}" if axes else ""))
    return 0
