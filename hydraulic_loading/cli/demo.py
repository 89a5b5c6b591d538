"""demo (the main job: the rig on the simulated bench, shown) and freqresp (the Bode test)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..jsonio import dumps
from ..runs.graph import run_on_graph
from ..runs.launch import GraphError
from ..scenarios import load_scenario
from .common import DAMPING_CHOICES, CliError, _load, _num, _prepare_out
from .runs import cmd_paper


def cmd_freqresp(args: argparse.Namespace) -> int:
    """Stepped-sine Bode test of the position loop (closed and open, margins) and of the force loop."""
    from ..progress import Progress
    from ..runs.freqresp import TestSignal, plot_bode, run_freqresp
    from ..tables import fmt, grid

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


def cmd_demo(args: argparse.Namespace) -> int:
    """The main job: the paper comparison offline, then the constant-force case on the node graph with
    both damping laws, recorded, analysed and compared; prints where the reports are."""
    import time as _time

    from ..analysis.analyze import analyze_bag, write_report
    from ..analysis.compare import compare_bags, compare_markdown, write_comparison
    from ..progress import Progress

    out = Path(args.out) if args.out else Path("out") / _time.strftime("demo-%Y%m%d-%H%M%S")
    out = _prepare_out(str(out))
    print("== 1/4 the paper's four cases, offline: the paper's two damping laws and ours (scheduled) ==")
    paper_args = argparse.Namespace(json=False, out=str(out / "paper"), set=None, ros=False)
    cmd_paper(paper_args)
    bags = []
    from ..scenarios import rig_profile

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
