"""The ``hydraulic-loading`` command: simulate, paper, and (with ROS) run, param, record and analysis."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

from .bags.finalize import BagError
from .contract import PACING, Pacing
from .core.bench.plant import PlantInputError
from .core.control.force.controller import OuterInputError
from .core.control.force.estimator import EstimatorInputError
from .core.control.position.law import ControllerInputError
from .core.control.position.observer import ObserverInputError
from .core.params import OuterParams, ParameterError, choices_of
from .jsonio import dumps
from .runs.graph import run_on_graph
from .runs.launch import GraphError
from .scenarios import PLANT_EVENT_TIMES, ScenarioError, load_scenario, pre_test_zero

DAMPING_CHOICES = choices_of(OuterParams, "damping_mode")  # the parameter metadata is the one source
CORE_INPUT_ERRORS = (EstimatorInputError, ControllerInputError, ObserverInputError, OuterInputError, PlantInputError)


class CliError(Exception):
    """A user error: printed as one line, exit code 2."""


def _num(value: float | None) -> str:
    """A metric for a person: 4 significant digits, '-' when there is none (never settled)."""
    return "-" if value is None else f"{value:.4g}"


def _overrides(args: argparse.Namespace, sources: dict[str, str] | None = None) -> dict[str, Any]:
    """The command line's parameter overrides; ``sources`` gets where each came from (for errors)."""
    from .paramtypes import ValueTypeError, value_of

    out: dict[str, Any] = {}
    src = sources if sources is not None else {}
    from .scenarios import profile, resolve_tuning

    sensors, valve = getattr(args, "sensors", None), getattr(args, "valve", None)
    for kind, name in (("sensors", sensors), ("valve", valve)):
        if name:
            values = profile(kind, name)
            out.update(values)
            src.update(dict.fromkeys(values, f"--{kind} {name}"))
    if hasattr(args, "tuning"):
        for name in resolve_tuning(sensors, valve, args.tuning):
            values = profile("tuning", name)
            out.update(values)
            src.update(dict.fromkeys(values, f"--tuning {name}"))
    for flag, name in (("damping", "outer.damping_mode"), ("duration", "duration"),
                       ("control_period", "control_period")):
        if getattr(args, flag, None) is not None:
            out[name] = args.__dict__[flag]
            src[name] = f"--{flag.replace('_', '-')}"
    for item in getattr(args, "set", None) or []:
        name, sep, value = item.partition("=")
        if not sep:
            raise CliError(f"--set expects NAME=VALUE, got '{item}'")
        try:
            out[name] = value_of(value, f"--set {name}")
        except ValueTypeError as exc:
            raise CliError(str(exc)) from None
        src[name] = f"--set {name}"
    return out


def _load(scenario: str, args: argparse.Namespace, extra: dict[str, Any] | None = None) -> tuple[Any, Any, dict]:
    """The scenario with the command line's overrides (and ``extra`` under them); errors name their source."""
    sources: dict[str, str] = {}
    overrides = {**(extra or {}), **_overrides(args, sources)}
    zero = getattr(args, "pre_test_zero", None)
    if zero is not None:
        overrides = pre_test_zero(scenario, overrides, zero, sources)
        sources.update({k: f"--pre-test-zero {zero:g}" for k in ("spectrum.start_time", *PLANT_EVENT_TIMES)})
    config, path = load_scenario(scenario, overrides, sources)
    return config, path, overrides


def _prepare_out(path: str | None) -> Path | None:
    """A new or empty, writable output directory (created); a CliError saying what is wrong otherwise."""
    if path is None:
        return None
    out = Path(path)
    for parent in (out, *out.parents):
        if parent.exists() and not parent.is_dir():
            what = "is a file" if parent == out else f"is under '{parent}', which is a file"
            raise CliError(f"--out '{out}' {what}; give a directory path")
    if out.exists() and any(out.iterdir()):
        raise CliError(f"output directory '{out}' is not empty; choose a new one or remove it")
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".write_test"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise CliError(f"--out '{out}' is not writable ({exc.strerror}); choose another directory") from None
    return out


def cmd_simulate(args: argparse.Namespace) -> int:
    from .progress import Progress
    from .runs.offline import simulate

    config, _, _ = _load(args.scenario, args)
    out = _prepare_out(args.out)
    bar = Progress(f"simulate {config.run.scenario}", enabled=None if not args.json else False)
    result = simulate(config, progress=bar.update)
    bar.close()
    summary = result.summary()
    _report(args, result, summary, out, outcome_lines(summary))
    return _diverged(summary)


def cmd_freqresp(args: argparse.Namespace) -> int:
    """Stepped-sine Bode test of the position loop (closed and open, margins) and of the force loop."""
    from .progress import Progress
    from .runs.freqresp import TestSignal, plot_bode, run_freqresp
    from .tables import fmt, grid

    config, path, overrides = _load(args.scenario, args)
    if not 0.0 < args.low < args.high:
        raise CliError(f"--low {args.low} and --high {args.high} must satisfy 0 < low < high (Hz)")
    nyquist = 0.5 / config.run.control_period
    if args.high >= nyquist:
        raise CliError(f"--high {args.high} Hz is at or above the Nyquist frequency {nyquist:g} Hz of the control period")
    loops = ("position", "force") if args.loop == "both" else (args.loop,)
    out = _prepare_out(args.out)
    bar = Progress(f"freqresp {config.run.scenario}", enabled=None if not args.json else False)
    runner = None
    if args.ros:  # the force programme on the node graph (composed, lockstep), recorded when --out is given
        def runner(cfg: Any, program: dict[str, Any]) -> tuple[dict[str, Any], list[dict[str, Any]]]:
            run_cfg = cfg.with_values(program)
            try:
                res = run_on_graph(run_cfg, path, {**overrides, **program}, "lockstep", True, out,
                                   record=out is not None, domain_id=args.domain_id)
            except GraphError as exc:
                raise CliError(str(exc)) from None
            return res.series, res.extra["trips"]
    try:
        doc = run_freqresp(config, loops, args.low, args.high, args.points,
                           TestSignal(force_amplitude=args.force_amplitude), args.jobs, bar.update, runner)
    finally:
        bar.close()
    doc["force_loop_on"] = "graph" if args.ros else "offline"
    doc["scenario"] = config.run.scenario
    if out is not None:
        doc["plot"] = str(plot_bode(doc, out / "bode.png"))
        (out / "freqresp.json").write_text(dumps(doc, indent=1))
    if args.json:
        print(dumps(doc))
        return 0
    rows = []
    pos, frc = doc.get("position"), doc.get("force")
    force_at = dict(zip(frc["frequencies_hz"], zip(frc["closed_db"], frc["closed_deg"], strict=True), strict=True)) if frc else {}
    for i, f in enumerate(doc["frequencies_hz"]):
        row = [fmt(f)]
        if pos:
            row += [fmt(pos["closed_db"][i]), fmt(pos["closed_deg"][i]), fmt(pos["open_db"][i]), fmt(pos["open_deg"][i])]
        if frc:
            row += [fmt(force_at[f][0]), fmt(force_at[f][1])] if f in force_at else ["-", "-"]
        rows.append(row)
    head = ["f (Hz)"] + (["x/x_c dB", "deg", "L dB", "L deg"] if pos else []) + (["F/F_r dB", "deg"] if frc else [])
    print(grid(head, rows))
    print(f"\nposition law {doc['position_law']}, valve {doc['valve_natural_frequency_hz']:g} Hz")
    if pos:
        print(f"position loop: -3 dB {fmt(pos['bandwidth_hz'])} Hz; gain margin {fmt(pos['gain_margin_db'])} dB at "
              f"{fmt(pos['phase_crossover_hz'])} Hz; phase margin {fmt(pos['phase_margin_deg'])} deg at "
              f"{fmt(pos['crossover_hz'])} Hz")
    if frc:
        bw = (f"-3 dB {fmt(frc['bandwidth_hz'])} Hz" if frc["bandwidth_hz"] is not None
              else f"-3 dB not reached up to {fmt(frc['bandwidth_at_least_hz'])} Hz")
        held = ", ".join(fmt(f) for f in frc["stopped_at_hz"])
        print(f"force loop: {bw}; peak {fmt(frc['peak_db'])} dB"
              + (f"; not held at {held} Hz ({', '.join(frc['stopped_by'])})" if held else ""))
    if out is not None:
        print(f"\nwrote {out / 'freqresp.json'} and {doc['plot']}" + (f" and the force test's bag {out / 'bag'}"
                                                                         if args.ros and frc else ""))
    return 0


def _diverged(summary: dict[str, Any]) -> int:
    """Exit code 4 when the supervisor stopped the run because an estimate diverged (the run is not ok)."""
    if any(t.get("source") == "estimate diverged" for t in summary.get("trips") or []):
        print("hydraulic-loading: the run was stopped: a state estimate diverged (see trips)", file=sys.stderr)
        return 4
    return 0


def cmd_paper(args: argparse.Namespace) -> int:
    from . import paper
    from .core.params import PlantParams
    from .paper import PAPER_RUNS, claim_verdicts, compare_case
    from .progress import Progress
    from .tables import paper_table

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
        from .analysis.paper_report import write_paper_report

        report = write_paper_report(results, comparison, laws, out, write_bags=not getattr(args, "ros", False))
    if args.json:
        print(dumps({"laws": laws, "cases": comparison, "claims": claim_verdicts(comparison),
                     "report": str(report) if report else None}))
    else:
        print(paper_table(comparison, laws))
        if report is not None:
            print(f"report: {report}")
    return 0


def _report(args: argparse.Namespace, result: Any, summary: dict[str, Any], out: Path | None,
            lines: list[str]) -> None:
    """Write ``result`` as a bag into ``out`` (when it is the caller's to write), then print the summary: one JSON
    object, or the run's table with ``lines`` under it."""
    from .tables import run_table

    if out is not None and result is not None:
        from .bags.offline_bag import write_run

        summary["bag"] = str(write_run(result, out))
    if args.json:
        print(dumps(summary))
        return
    print(run_table(summary))
    print("\n".join(lines))
    if out is not None:
        print(f"\nwrote {out}")


def outcome_lines(summary: dict[str, Any]) -> list[str]:
    """How a run ended, for a person: every trip, then the latched safety action."""
    lines = [f"trip at t = {tr['time']:.4f} s: {tr['source']} -> {tr['action']} ({tr['message']})"
             for tr in summary.get("trips") or []]
    return [*lines, f"latched safety action: {summary.get('safety_action') or 'none'}"]


def realtime_lines(summary: dict[str, Any]) -> list[str]:
    """What a person reads after a realtime run: the rate held, misses, latency, trips and the latched action."""
    rt = summary["realtime"]
    us = 1e6
    lines = [f"realtime: {rt['hardware']} hardware, period {rt['period_s'] * 1e3:g} ms, {rt['ticks']} of "
             f"{rt['ticks_due']} ticks, {rt['on_time_pct']:.3f} % on time, {rt['deadline_misses']} deadline misses, "
             f"{rt['skipped_samples']} skipped samples; latency p50 {rt['latency_p50_s'] * us:.0f} us, p99 "
             f"{rt['latency_p99_s'] * us:.0f} us; cycle p99 {rt['cycle_p99_s'] * us:.0f} us"
             + ("" if rt["sched_fifo"] else " (no SCHED_FIFO: run as root or with CAP_SYS_NICE)")]
    lines += outcome_lines(summary)
    if rt.get("stop_reason"):
        lines.append(f"the run ended early: {rt['stop_reason']}")
    return lines


def cmd_realtime(args: argparse.Namespace, config: Any = None) -> int:
    """The realtime controller: the control stages in one fixed-rate loop on a hardware interface."""
    from .hardware import HardwareError
    from .runs.launch import GraphError
    from .runs.realtime import run_realtime

    on_graph = config is not None  # from `run`: the realtime_controller executable on its own ROS domain
    if config is None:
        config, _, _ = _load(args.scenario, args)
    out = _prepare_out(args.out)
    try:
        if on_graph:
            from .hardware import available
            from .runs.realtime import run_realtime_node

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
    from .progress import Progress
    from .tables import run_table

    config, path, overrides = _load(args.scenario, args)
    if args.pacing == Pacing.REALTIME.value and not args.graph:
        return cmd_realtime(args, config)
    out = _prepare_out(args.out)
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
    return _diverged(summary)


def cmd_param(args: argparse.Namespace) -> int:
    """What ``ros2 param list|get|describe|set|dump|load`` print, through the same services."""
    from .ros.param_tool import ParamClient, ParamToolError

    nodes = [args.node] if args.node else ["bench_simulator", "impedance_controller", "position_controller",
                                           "rbf_observer", "bag_recorder"]
    optional = set() if args.node else {"bag_recorder"}  # `param list` of a rig that records: every node
    if args.action != "list" and not args.node:
        raise CliError(f"param {args.action} needs NODE")
    need = {"get": "NAME", "describe": "NAME", "set": "NAME and VALUE", "load": "FILE"}.get(args.action)
    if need and (not args.name or (args.action == "set" and args.value is None)):
        raise CliError(f"param {args.action} needs NODE {need}")
    for node in nodes:
        try:
            client = ParamClient(node, timeout=args.timeout if node not in optional else min(args.timeout, 2.0))
        except ParamToolError as exc:
            if node in optional:
                continue
            raise CliError(str(exc)) from None
        try:
            _param_action(args, client, len(nodes) > 1)
        except ParamToolError as exc:
            raise CliError(str(exc)) from None
        finally:
            client.close()
    return 0


def _param_action(args: argparse.Namespace, client: Any, grouped: bool) -> None:
    from .paramsfile import params_yaml
    from .ros.param_tool import ParamToolError, format_describe, format_get, parse_value

    if args.action == "list":
        if grouped:
            print(f"{client.target}:")
        for name in client.list():
            print(f"  {name}")
    elif args.action == "get":
        values = client.get_messages([args.name])
        if not values or values[0].type == 0:
            raise CliError(f"{client.target} has no parameter '{args.name}' (list them: param list "
                           f"{client.target.rsplit('/', 1)[-1]})")
        print(dumps(client.get([args.name])[args.name]) if args.json else format_get(values[0]))
    elif args.action == "describe":
        try:
            d = client.describe([args.name])
        except ParamToolError:
            d = []
        if not d or d[0].type == 0:
            raise CliError(f"{client.target} has no parameter '{args.name}'")
        print(format_describe(d[0]))
    elif args.action == "dump":
        text = params_yaml(client.target, client.get(client.list()))
        if args.name:
            Path(args.name).write_text(text)
            print(f"wrote {args.name}", file=sys.stderr)
        else:
            print(text, end="")
    elif args.action == "load":
        from .scenarios import parameters_of

        values = parameters_of(Path(args.name))
        read_only = {d.name for d in client.describe(list(values)) if d.read_only}
        for name in sorted(read_only):
            print(f"Skipped parameter {name} (read-only: set at start only)")
        results = client.set_many({k: v for k, v in values.items() if k not in read_only})
        for name, ok, reason in results:  # as `ros2 param load`: a refused one on stderr, the exit code stays 0
            if ok:
                print(f"Set parameter {name} successful")
            else:
                print(f"Set parameter {name} failed: {reason}", file=sys.stderr)
    else:
        ok, reason = client.set(args.name, parse_value(args.value))
        if not ok:  # as `ros2 param set`: the reason on stderr, exit code 0
            print(f"Setting parameter failed: {reason}", file=sys.stderr)
        else:
            print("Set parameter successful")


def _report_dir(bag: Path, suffix: str) -> Path:
    return bag.parent / f"{bag.name}_{suffix}"


def cmd_analyze(args: argparse.Namespace) -> int:
    from .analysis.analyze import analyze_bag, write_report
    from .tables import run_table

    bag = Path(args.bag)
    result = analyze_bag(bag)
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
    from .analysis.compare import compare_bags, compare_markdown, write_comparison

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
    from .bags.finalize import recover

    res = recover(Path(args.path), Path(args.out) if args.out else None)
    info = {"bag": str(res.bag), "messages": res.messages, "truncated": res.truncated,
            "last_time_s": res.end_time_ns * 1e-9, "counts": res.counts}
    if args.json:
        print(dumps(info))
    else:
        state = "truncated journal (the recorder was killed)" if res.truncated else "complete journal"
        print(f"recovered {res.messages} messages up to t = {info['last_time_s']:.4f} s from a {state}: {res.bag}")
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    """N offline runs over a grid and seeds on a process pool: one table, one JSON, one plot."""
    from .progress import Progress
    from .runs.sweep import METRICS, SweepError, parse_axis, plot, points, sweep
    from .tables import fmt, grid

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


def cmd_bag_params(args: argparse.Namespace) -> int:
    from .bags.replay import params_file_of

    text, n_changes = params_file_of(Path(args.bag))
    if args.out:
        Path(args.out).write_text(text)
        note = f" ({n_changes} live change(s) listed in its header, not replayed)" if n_changes else ""
        print(f"wrote {args.out}{note}; re-simulate: hydraulic-loading simulate {args.out}", file=sys.stderr)
    else:
        print(text, end="")
    return 0


def cmd_reset(args: argparse.Namespace) -> int:
    """Clear the latched safety action (the std_srvs/Trigger service of the outer loop)."""
    import rclpy
    from std_srvs.srv import Trigger

    from .ros.param_tool import full_name

    own = not rclpy.ok()
    if own:
        rclpy.init(args=[])
    node = rclpy.create_node("reset_tool")
    try:
        client = node.create_client(Trigger, f"{full_name(args.node)}/reset")
        if not client.wait_for_service(timeout_sec=args.timeout):
            raise CliError(f"{full_name(args.node)}/reset did not answer within {args.timeout:g} s; "
                           "is the rig running in this ROS_DOMAIN_ID?")
        fut = client.call_async(Trigger.Request())
        rclpy.spin_until_future_complete(node, fut, timeout_sec=args.timeout)
        if fut.result() is None:
            raise CliError("no answer from the reset service")
        print(fut.result().message)
    finally:
        node.destroy_node()
        if own:
            rclpy.try_shutdown()
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    """The main job: the paper comparison offline, then the constant-force case on the node graph with
    both damping laws, recorded, analysed and compared; prints where the reports are."""
    import time as _time

    from .analysis.analyze import analyze_bag, write_report
    from .analysis.compare import compare_bags, compare_markdown, write_comparison
    from .progress import Progress

    out = Path(args.out) if args.out else Path("out") / _time.strftime("demo-%Y%m%d-%H%M%S")
    out = _prepare_out(str(out))
    print("== 1/4 the paper's four cases, offline: the paper's two damping laws and ours (scheduled) ==")
    paper_args = argparse.Namespace(json=False, out=str(out / "paper"), set=None, ros=False)
    cmd_paper(paper_args)
    bags = []
    from .scenarios import rig_profile

    for i, law in enumerate(DAMPING_CHOICES, start=2):
        print(f"== {i}/4 constant_force ({args.duration:g} s) on the four-node graph (composed, the recorder in its "
              f"process), {law} damping, realistic sensors (R1), default protections, recorded ==")
        over = {**rig_profile("realistic"), "outer.damping_mode": law, "duration": args.duration}
        config, path = load_scenario("constant_force", over)
        run_dir = out / f"graph_{law}"
        run_dir.mkdir(parents=True)
        bar = Progress(f"run {law}")
        res = run_on_graph(config, path, over, "lockstep", True, run_dir, bar.update, record=True)
        bar.close()
        bag = Path(res.extra["bag"])
        report = write_report(analyze_bag(bag), run_dir / "report")
        bags.append(bag)
        h = res.metrics["headline"]
        print(f"   {res.extra['steps_per_second']:.0f} steps/s; overshoot {h['overshoot_pct']:.2f} %, "
              f"settling {_num(h['settling_time_s'])} s; report: {report}")
    cmp = compare_bags(bags)
    cmp_report = write_comparison(cmp, out / "compare_damping_laws")
    print("== fixed vs variable vs scheduled on the graph ==")
    print(compare_markdown(cmp))
    print(f"\nreports:\n  paper comparison: {out / 'paper' / 'report.md'}\n  graph runs: "
          f"{out / 'graph_fixed' / 'report' / 'report.md'}, {out / 'graph_variable' / 'report' / 'report.md'}, "
          f"{out / 'graph_scheduled' / 'report' / 'report.md'}\n  fixed vs variable vs scheduled: {cmp_report}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hydraulic-loading",
        description="Servo-hydraulic loading rig with compliance control: simulate, run, record, analyse.",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    def run_options(p: argparse.ArgumentParser, zero: bool = True) -> None:
        p.add_argument("--damping", choices=DAMPING_CHOICES, help="damping law of the outer loop")
        p.add_argument("--sensors", metavar="PROFILE", help="sensor profile layered on the scenario: ideal, realistic "
                       "(R1), r0.5, r2 (config/sensors) or a params file")
        p.add_argument("--valve", metavar="PROFILE", help="servo-valve profile layered on the scenario: ideal (static, "
                       "the paper's), realistic (150 Hz), 100hz (config/valve) or a params file")
        p.add_argument("--tuning", metavar="PROFILE", action="append", help="controller tuning layered on the "
                       "profiles (config/tuning or a params file; repeatable): auto (the default: the tuning measured "
                       "with the --sensors and --valve profiles), none (the code defaults: the paper's), or a name")
        p.add_argument("--duration", type=float, help="simulated duration in s (default: the scenario's)")
        if zero:
            p.add_argument("--pre-test-zero", type=float, metavar="SECONDS", help="hold the rig still and zero the "
                           "load cell for this long before the programme (spectrum.start_time; the run, and the "
                           "plant's own events, move that much later; --duration stays the programme's)")
        p.add_argument("--control-period", type=float, help="control period in s (default: the scenario's)")
        p.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a parameter, e.g. outer.damping_range=1e5")
        p.add_argument("--json", action="store_true", help="print one JSON object instead of tables")
        p.add_argument("--out", help="write the run (bag, metrics) into this new directory")

    p = sub.add_parser("simulate", help="run a scenario offline (the whole loop in one process)")
    p.add_argument("scenario", help="scenario name from config/scenarios, or a YAML path")
    run_options(p)
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("freqresp", help="stepped-sine Bode test of the position loop (margins) and the force loop")
    p.add_argument("scenario", help="scenario name from config/scenarios, or a YAML path (its bench and gains)")
    p.add_argument("--loop", choices=("position", "force", "both"), default="both")
    p.add_argument("--low", type=float, default=2.0, help="lowest test frequency in Hz (default 2)")
    p.add_argument("--high", type=float, default=300.0, help="highest test frequency in Hz (default 300; the force "
                   "loop stops at 100)")
    p.add_argument("--points", type=int, default=24, help="log-spaced test frequencies (default 24)")
    p.add_argument("--force-amplitude", type=float, default=50.0, help="force-loop sine amplitude in N (default 50)")
    p.add_argument("--jobs", type=int, help="worker processes (default: all cores)")
    p.add_argument("--ros", action="store_true", help="run the force-loop test on the node graph (composed, lockstep; "
                   "recorded as a bag with --out)")
    p.add_argument("--domain-id", type=int, help="--ros: ROS_DOMAIN_ID of the run (default: a free one in 40-99)")
    run_options(p, zero=False)
    p.set_defaults(func=cmd_freqresp)

    p = sub.add_parser("sweep", help="offline runs over a parameter grid and seeds on a process pool")
    p.add_argument("scenario", help="scenario name from config/scenarios, or a YAML path")
    p.add_argument("--grid", action="append", metavar="NAME=V1,V2,...", help="a swept parameter (repeatable: "
                   "the product of all axes is run)")
    p.add_argument("--seeds", type=int, default=1, help="runs per grid point, plant.seed 0..N-1 (default 1)")
    p.add_argument("--jobs", type=int, help="worker processes (default: all cores)")
    run_options(p)
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("demo", help="the main job: run the rig on the simulated bench and show the result")
    p.add_argument("--out", help="where to write the demo's runs and reports (default: a new folder under out/)")
    p.add_argument("--duration", type=float, default=2.0, help="sim seconds of each graph run (default 2)")
    p.set_defaults(func=cmd_demo, set=None)

    p = sub.add_parser("run", help="run a scenario on the ROS 2 node graph (four nodes, isolated domain)")
    p.add_argument("scenario", help="scenario name from config/scenarios, or a YAML path")
    p.add_argument("--pacing", choices=PACING, default=Pacing.LOCKSTEP.value)
    p.add_argument("--composed", action="store_true", help="all four nodes in one process on one executor")
    p.add_argument("--domain-id", type=int, help="ROS_DOMAIN_ID of the run (default: a free one in 40-99)")
    p.add_argument("--no-record", action="store_true", help="do not record a bag (metrics from a live collector)")
    p.add_argument("--hardware", default="simulated", metavar="NAME", help="--pacing realtime: the hardware "
                   "interface of the realtime controller (simulated, topics, or a driver's entry-point name)")
    p.add_argument("--graph", action="store_true", help="--pacing realtime: run the node graph on the wall clock "
                   "instead of the realtime controller")
    run_options(p)
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("realtime", help="the realtime controller: the control stages in one fixed-rate loop on a "
                       "hardware interface (what run --pacing realtime runs)")
    p.add_argument("scenario", help="scenario name from config/scenarios, or a YAML path")
    p.add_argument("--hardware", default="simulated", metavar="NAME", help="hardware interface: simulated (the "
                   "bench on the wall clock), topics (a driver in another process), or a driver's entry-point name")
    run_options(p)
    p.set_defaults(func=cmd_realtime)

    p = sub.add_parser("param", help="list / get / describe / set / dump / load a node's parameters (`ros2 param`)")
    p.add_argument("action", choices=("list", "get", "describe", "set", "dump", "load"))
    p.add_argument("node", nargs="?", help="node name, e.g. position_controller (namespace /rig) or "
                   "/rig/position_controller (list: every rig node when left out)")
    p.add_argument("name", nargs="?", help="get / describe / set: the parameter; dump: a file to write (default: "
                   "stdout); load: the params file")
    p.add_argument("value", nargs="?", help="set: the value, typed as rcl does (3.0 double, 3 integer)")
    p.add_argument("--timeout", type=float, default=10.0)
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_param)

    p = sub.add_parser("reset", help="clear the latched safety action of a running rig")
    p.add_argument("--node", default="impedance_controller")
    p.add_argument("--timeout", type=float, default=10.0)
    p.set_defaults(func=cmd_reset)

    p = sub.add_parser("paper", help="the paper's four cases under both damping laws, next to Tables 2-5")
    p.add_argument("--json", action="store_true")
    p.add_argument("--out", help="write one bag per run and paper.json into this new directory")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a parameter in every case")
    p.add_argument("--ros", action="store_true", help="run the cases on the node graph (recorded), not offline")
    p.add_argument("--sensors", metavar="PROFILE", help="sensor profile for every case (default: ideal, the paper's)")
    p.add_argument("--valve", metavar="PROFILE", help="servo-valve profile for every case (default: ideal, static)")
    p.add_argument("--tuning", metavar="PROFILE", action="append", help="controller tuning for every case "
                   "(default auto: the tuning measured with the profiles; none: the paper's)")
    p.set_defaults(func=cmd_paper)

    p = sub.add_parser("analyze", help="metrics, plots and report.md from a bag")
    p.add_argument("bag")
    p.add_argument("--out", help="where to write plots and report.md (default: BAG_report next to the bag)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_analyze)

    p = sub.add_parser("compare", help="metrics of several bags side by side, overlay plots")
    p.add_argument("bags", nargs="+")
    p.add_argument("--out", help="where to write compare.md and the overlays (default: compare_report next to the first)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("bag", help="bag tools: recover what a killed recorder left")
    bag_sub = p.add_subparsers(dest="bag_command", required=True)
    r = bag_sub.add_parser("recover", help="turn a killed recorder's journal into a readable bag")
    r.add_argument("path", help="the bag path the recorder was writing")
    r.add_argument("--out", help="write the recovered bag here (default: PATH)")
    r.add_argument("--json", action="store_true")
    r.set_defaults(func=cmd_bag_recover)
    r = bag_sub.add_parser("params", help="the run's parameters as a params file (simulate FILE re-runs it)")
    r.add_argument("bag")
    r.add_argument("-o", "--out", help="write the params file here (default: stdout)")
    r.set_defaults(func=cmd_bag_params)
    return parser


def main(argv: list[str] | None = None) -> int:
    # network rule: DDS discovery stays on this machine unless the user says otherwise
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    profile = Path(__file__).resolve().parent.parent / "config" / "fastdds_localhost.xml"
    if profile.is_file():
        os.environ.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(profile))
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (CliError, ScenarioError, ParameterError, GraphError, BagError) as exc:
        print(f"hydraulic-loading: error: {exc}", file=sys.stderr)
        return 2
    except (FloatingPointError, *CORE_INPUT_ERRORS) as exc:
        print(f"hydraulic-loading: error: the run diverged ({exc}); reduce the control period or the gains",
              file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("hydraulic-loading: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader of our output went away (e.g. `| head`)
        return 0
    except OSError as exc:  # a full disk, a path that went away: one line, not a traceback
        where = f" '{exc.filename}'" if exc.filename else ""
        print(f"hydraulic-loading: error: cannot write{where}: {exc.strerror or exc}; free space or choose "
              "another --out", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
