"""What the commands share: the overrides from the command line, loading, output and the run's report."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..core.bench.plant import PlantInputError
from ..core.control.force.controller import OuterInputError
from ..core.control.force.estimator import EstimatorInputError
from ..core.control.position.law import ControllerInputError
from ..core.control.position.observer import ObserverInputError
from ..core.params import OuterParams, choices_of
from ..jsonio import dumps
from ..scenarios import PLANT_EVENT_TIMES, load_scenario, pre_test_zero

DAMPING_CHOICES = choices_of(OuterParams, "damping_mode")  # the parameter metadata is the one source
CORE_INPUT_ERRORS = (EstimatorInputError, ControllerInputError, ObserverInputError, OuterInputError, PlantInputError)


class CliError(Exception):
    """A user error: printed as one line, exit code 2."""


def _num(value: float | None) -> str:
    """A metric for a person: 4 significant digits, '-' when there is none (never settled)."""
    return "-" if value is None else f"{value:.4g}"


def _overrides(args: argparse.Namespace, sources: dict[str, str] | None = None) -> dict[str, Any]:
    """The command line's parameter overrides; ``sources`` gets where each came from (for errors)."""
    from ..paramtypes import ValueTypeError, value_of

    out: dict[str, Any] = {}
    src = sources if sources is not None else {}
    from ..scenarios import profile, resolve_tuning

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
    overrides = {**(extra or {}), **procedure_overrides(getattr(args, "procedure", None), sources),
                 **_overrides(args, sources)}
    zero = getattr(args, "pre_test_zero", None)
    if zero is not None:
        overrides = pre_test_zero(scenario, overrides, zero, sources)
        sources.update({k: f"--pre-test-zero {zero:g}" for k in ("spectrum.start_time", *PLANT_EVENT_TIMES)})
    config, path = load_scenario(scenario, overrides, sources)
    return config, path, overrides


def procedure_overrides(path: str | None, sources: dict[str, str]) -> dict[str, Any]:
    """``--procedure FILE``: the programme, the run's length (its ``max_duration``) and its ``parameters``; the
    command line's own overrides win."""
    if not path:
        return {}
    from ..core.control.procedure import load_procedure
    from ..scenarios import _profile_file

    found = _profile_file("procedures", path)  # a name from config/procedures, or a file
    procedure = load_procedure(found or path)
    out = {**procedure.parameters, "spectrum.kind": "procedure", "spectrum.procedure": str(Path(found or path).resolve()),
           "duration": procedure.max_duration}
    sources.update(dict.fromkeys(procedure.parameters, f"{path}: parameters"))
    sources.update(dict.fromkeys(("spectrum.kind", "spectrum.procedure", "duration"), f"--procedure {path}"))
    return out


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


def _diverged(summary: dict[str, Any]) -> int:
    """Exit code 4 when the supervisor stopped the run because an estimate diverged (the run is not ok)."""
    if any(t.get("source") == "estimate diverged" for t in summary.get("trips") or []):
        print("hydraulic-loading: the run was stopped: a state estimate diverged (see trips)", file=sys.stderr)
        return 4
    return 0


def outcome_code(summary: dict[str, Any]) -> int:
    """How a run ended, as the realtime commands say it: 4 an estimate diverged, 3 it ended early (a safety stop,
    a node that left), 5 it ran to its end under a latched hold or unload, else 0."""
    code = _diverged(summary)
    if code:
        return code
    action = summary.get("safety_action") or "none"
    if action == "stop" or summary.get("ended_early_at_s") is not None:
        print(f"hydraulic-loading: the run ended early ({'a safety stop' if action == 'stop' else 'see above'})",
              file=sys.stderr)
        return 3
    if action not in ("none", "indicate"):
        print(f"hydraulic-loading: the run completed under a latched safety action: {action}", file=sys.stderr)
        return 5
    procedure = summary.get("procedure")
    if procedure is not None and procedure.get("ended") is None:
        print(f"hydraulic-loading: the procedure did not end within the run's {summary.get('duration_s')} s (step "
              f"{procedure['step']} of {procedure['steps']}, {procedure['state']}): give a longer --duration",
              file=sys.stderr)
        return 6
    return 0


def _report(args: argparse.Namespace, result: Any, summary: dict[str, Any], out: Path | None,
            lines: list[str]) -> None:
    """Write ``result`` as a bag into ``out`` (when it is the caller's to write), then print the summary: one JSON
    object, or the run's table with ``lines`` under it."""
    from ..tables import run_table

    if out is not None and result is not None:
        from ..bags.offline_bag import write_run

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
    return [*lines, *procedure_lines(summary.get("procedure")),
            f"latched safety action: {summary.get('safety_action') or 'none'}"]


def procedure_lines(p: dict[str, Any] | None) -> list[str]:
    """A procedure's end and counts, for a person."""
    if p is None:
        return []
    end = p["ended"] or f"not ended ({p['state']})"
    lines = [f"procedure {p['procedure']}: {end}; step {p['step']} of {p['steps']} ({p['step_name']}); "
             f"{p['cycles']:g} programmed full cycles, {p['measured_cycles']:g} rainflow cycles of the measured force"
             + (f", Miner damage {p['damage']:.4g}" if p.get("damage") is not None else "")]
    if p.get("stiffness_reference_n_per_m") is not None:
        lines.append(f"procedure stiffness reference {p['stiffness_reference_n_per_m']:.1f} N/m, last cycle "
                     f"{p['stiffness_drop_pct']:+.2f} % below it")
    return lines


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
