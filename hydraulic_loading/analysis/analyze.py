"""`hydraulic-loading analyze BAG`: the core metrics applied to a bag's topics, plots and report.md."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from ..bags.finalize import BagError
from ..bags.reader import bag_series, open_bag, recorded_procedure
from ..bags.run_config import config_from_manifest, parameter_changes
from ..contract import SERIES_TOPICS
from ..core.analysis.fatigue import BasquinCurve, fatigue_summary
from ..core.analysis.run_metrics import run_metrics
from ..core.config import RigConfig
from ..core.control.procedure import build_programme
from ..jsonio import dumps
from ..tables import UNITS, fmt, grid
from .procedure import RecordedProgramme, procedure_report_lines


def analyze_bag(path: Path, sn_curve: BasquinCurve | None = None) -> dict[str, Any]:
    """Metrics of a bag, with its manifest summary, what (if anything) was lost and the rainflow count of the
    measured force (with ``sn_curve``, the Miner damage)."""
    t0 = time.perf_counter()
    # only what the analysis reads (skipping /clock and /rosout saves ~10 % of the reading)
    wanted = {*SERIES_TOPICS, "/rig/run_manifest", "/diagnostics", "/parameter_events", "/rig/procedure_status",
              "/rig/cycle_records"}
    contents = open_bag(Path(path), topics=wanted)
    warnings: list[str] = []
    if contents.manifest:
        config = config_from_manifest(contents.manifest)
    else:  # e.g. `ros2 bag record` of the contract topics on a real rig: analyse what is there
        config = RigConfig().with_values({"control_period": inferred_period(contents)})
        warnings.append("the bag has no run manifest (/rig/run_manifest): default parameters are assumed and the "
                        f"control period {config.run.control_period * 1e3:.4g} ms is inferred from the stamps; "
                        "the headline event and the load events come from the default scenario")
    series, loss = bag_series(contents, config.run.control_period)
    if not contents.raw.get("/rig/ground_truth"):
        warnings.append("no /rig/ground_truth (a real rig): every metric is on the load-cell reading")
    if loss["gaps_s"]:
        warnings.append(f"{len(loss['gaps_s'])} gap(s) in the recording (first at {loss['gaps_s'][0][0]:.4f} s); "
                        f"the metrics cover {loss['analysed_s'][0]:.4f}-{loss['analysed_s'][1]:.4f} s")
    if series["time"].size < 2:
        raise BagError(f"bag '{path}' holds fewer than two complete samples")
    procedure = recorded_procedure(contents)
    if config.spectrum.kind == "procedure":
        metrics = run_metrics(config, series, RecordedProgramme(config.spectrum.start_time))
        rainflow = fatigue_summary(series, None if procedure is None else procedure.get("cycles"), sn_curve)
    else:
        spectrum = build_programme(config.spectrum)
        metrics = run_metrics(config, series, spectrum)
        rainflow = fatigue_summary(series, spectrum.cycles(float(series["time"][-1])), sn_curve)
    m = contents.manifest
    summary = {
        "bag": str(path),
        "scenario": config.run.scenario,
        "damping": config.outer.damping_mode,
        "control_period_s": config.run.control_period,
        "duration_s": float(series["time"][-1] + config.run.control_period),
        # a procedure that ended ended the run: its bag is all there is
        "planned_duration_s": config.run.duration if procedure is None or procedure.get("ended") is None else
        float(series["time"][-1] + config.run.control_period),
        "manifest": {k: m.get(k) for k in ("source", "pacing", "seed", "version", "git_revision", "host")},
        "loss": loss,
        "parameter_changes": parameter_changes(contents),
        "safety_trips": safety_trips(contents),
        "operator_events": operator_events(contents),
        **metrics,
        "rainflow": rainflow,
        "procedure": procedure,
        "warnings": warnings,
        "analyze_time_s": time.perf_counter() - t0,
    }
    return {"summary": summary, "series": series, "config": config}


def inferred_period(contents: Any) -> float:
    """The control period from the median spacing of /rig/joint_states stamps (a bag without manifest)."""
    import numpy as np

    from ..bags.reader import _columns

    if not contents.raw.get("/rig/joint_states"):
        raise BagError(f"bag '{contents.path}' has no run manifest and no /rig/joint_states: nothing to analyse")
    ns, _ = _columns(contents, "/rig/joint_states")
    if ns.size < 2:
        raise BagError(f"bag '{contents.path}' holds fewer than two samples")
    return float(np.median(np.diff(np.sort(ns)))) * 1e-9


def _statuses(contents: Any, prefix: str) -> list[tuple[str, str, dict[str, str]]]:
    """(name after ``prefix``, message, values) of the /diagnostics statuses named ``prefix``..."""
    return [(st.name[len(prefix):], st.message, {kv.key: kv.value for kv in st.values})
            for msg in contents.decoded("/diagnostics") for st in msg.status if st.name.startswith(prefix)]


def safety_trips(contents: Any) -> list[dict[str, Any]]:
    """Safety trips recorded on /diagnostics (graph and offline bags alike)."""
    return [{"source": name, "time_s": float(v.get("time", "nan")), "action": v.get("action"),
             "cycles": v.get("cycles"), "message": message} for name, message, v in _statuses(contents, "safety: ")]


def operator_events(contents: Any) -> list[dict[str, Any]]:
    """Protection-relevant requests (reset, safety.* changes) recorded on /diagnostics: who, what, the answer."""
    return [{"node": name, "time_s": float(v.get("time", "nan")), "request": v.get("request"), "from": v.get("from"),
             "accepted": v.get("accepted") == "true", "reason": v.get("reason")}
            for name, _, v in _statuses(contents, "operator: ")]


def report_markdown(summary: dict[str, Any], plots: dict[str, Path]) -> str:
    s = summary
    lines = [f"# Run report: {s['scenario']} ({s['damping']} damping)", ""]
    man = s["manifest"]
    lines += ["| run | |", "|---|---|"]
    for k, v in (("bag", s["bag"]), ("source", man.get("source")), ("pacing", man.get("pacing")),
                 ("control period", f"{s['control_period_s'] * 1e3:g} ms"), ("duration", f"{s['duration_s']:g} s"),
                 ("seed", man.get("seed")), ("version", man.get("version")), ("git revision", man.get("git_revision")),
                 ("host", man.get("host"))):
        lines.append(f"| {k} | {v} |")
    loss = s["loss"]
    if loss["samples_lost"] or s["duration_s"] < s["planned_duration_s"] - 1e-9:
        lines += ["", f"**The bag covers {s['duration_s']:.3f} s of the planned {s['planned_duration_s']:g} s** "
                  f"({loss['samples_complete']} complete samples, {loss['samples_lost']} incomplete, e.g. a recovered "
                  "bag): the metrics cover that part."]
    lines += ["", "## Headline metrics", "",
              grid(["metric", "value", "unit"], [[k, fmt(v), UNITS.get(k, "")] for k, v in s["headline"].items()], True),
              "", "## Load events", "",
              grid(["event", "t (s)", "from (N)", "to (N)", "overshoot %", "rise (s)", "settling (s)", "ss error (N)"],
                   [[e["kind"], fmt(e["time"]), fmt(e["level_before"]), fmt(e["level_after"]), fmt(e["overshoot_pct"]),
                     fmt(e["rise_time_s"]), fmt(e["settling_time_s"]), fmt(e["steady_state_error_n"])] for e in s["events"]],
                   True), ""]
    est, obs = s["estimator"], s["observer"]
    lines += ["## Estimator and observer", "",
              f"- K_m_hat {est['stiffness_estimate_n_m']:.1f} N/m, true {est['stiffness_true_n_m']:.1f} "
              f"({est['stiffness_error_pct']:+.2f} %)",
              f"- x_e_hat {est['contact_position_estimate_m'] * 1e3:.3f} mm, true {est['contact_position_true_m'] * 1e3:.3f} mm",
              f"- observer RMS error: velocity {obs['velocity_rms_error_m_s']:.3g} m/s, "
              f"acceleration {obs['acceleration_rms_error_m_s2']:.3g} m/s^2", ""]
    if s["safety_trips"]:
        lines += ["## Safety trips", "",
                  grid(["t (s)", "source", "action", "cycles", "message"],
                       [[fmt(tr["time_s"]), tr["source"], str(tr["action"]), str(tr["cycles"]), tr["message"]]
                        for tr in s["safety_trips"]], True), ""]
    if s["operator_events"]:
        lines += ["## Operator requests", "",
                  grid(["t (s)", "node", "request", "from", "answer"],
                       [[fmt(e["time_s"]), e["node"], str(e["request"]), str(e["from"]),
                         "accepted" if e["accepted"] else f"refused: {e['reason']}"] for e in s["operator_events"]],
                       True), ""]
    if s["parameter_changes"]:
        lines += ["## Parameter changes during the run", "",
                  grid(["t (s)", "node", "parameter", "value"],
                       [[fmt(c["time_s"]), c["node"], c["name"], fmt(c["value"])] for c in s["parameter_changes"]], True), ""]
    rf = s["rainflow"]
    lines += ["## Cycles (rainflow of the measured force)", "",
              f"- {rf['cycles_applied']:g} cycles applied ({rf['reversals']} reversals) against "
              f"{fmt(rf.get('cycles_programmed'))} in the programme's reference; the programme counted "
              f"{fmt(rf['programme_cycles'])} complete cycles",
              f"- reversal gate {rf['gate_n']:.3g} N = {rf['gate_sigmas']:g} x the measured noise "
              f"{rf['noise_n']:.3g} N ({rf['noise_source']}); largest range {rf['largest_range_n']:.1f} N"]
    if "damage_applied" in rf:
        sn = rf["sn_curve"]
        lines.append(f"- Miner damage {rf['damage_applied']:.4g} applied, {fmt(rf.get('damage_programmed'))} "
                     f"programmed (Basquin F_f' {sn['strength_coefficient_n']:g} N, b {sn['exponent']:g})")
    lines += ["", *procedure_report_lines(s.get("procedure")), "## Plots", ""]
    for name, path in plots.items():
        lines += [f"### {name}", "", f"![{name}]({path.name})", ""]
    return "\n".join(lines)


def write_report(result: dict[str, Any], out: Path) -> Path:
    """Plots, report.md and metrics.json of an analysed bag in ``out``; returns the report path."""
    from .plots import plot_rainflow, plot_run

    s = result["summary"]
    plots = plot_run(result["series"], out, f"{s['scenario']} / {s['damping']}:")
    plots["rainflow"] = plot_rainflow(s["rainflow"], out, f"{s['scenario']}:")
    (out / "metrics.json").write_text(dumps(s, indent=1))
    report = out / "report.md"
    report.write_text(report_markdown(s, plots))
    return report
