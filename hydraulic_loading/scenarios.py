"""Scenario files: ROS parameter files (``/**: ros__parameters:``) validated against the params schema."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

from .core.config import RigConfig
from .core.params import ParameterError

PACKAGE = "hydraulic_loading"


class ScenarioError(ValueError):
    """A scenario cannot be found or is malformed; the message says what and where."""


def config_dirs() -> list[Path]:
    """Where ``config/`` may live: the source tree, then installed share dirs."""
    dirs = [Path(__file__).resolve().parent.parent / "config"]
    prefixes = [sys.prefix] + [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    dirs += [Path(p) / "share" / PACKAGE / "config" for p in prefixes]
    return [d for d in dirs if d.is_dir()]


def scenario_names() -> list[str]:
    """Names of the scenarios shipped in ``config/scenarios``."""
    names: set[str] = set()
    for d in config_dirs():
        names.update(p.stem for p in (d / "scenarios").glob("*.yaml"))
    return sorted(names)


def resolve(name_or_path: str) -> Path:
    """A scenario name (from config/scenarios) or a path -> the file's path."""
    p = Path(name_or_path)
    if p.is_dir():
        raise ScenarioError(f"'{p}' is a directory; give a scenario file (.yaml) or a scenario name "
                            f"({', '.join(scenario_names())})")
    if p.suffix in (".yaml", ".yml") or os.sep in name_or_path:
        if not p.is_file():
            raise ScenarioError(f"scenario file '{p}' does not exist")
        return p
    for d in config_dirs():
        cand = d / "scenarios" / f"{name_or_path}.yaml"
        if cand.is_file():
            return cand
    raise ScenarioError(
        f"unknown scenario '{name_or_path}'; known: {', '.join(scenario_names()) or '(none found)'}; or give a path"
    )


def parameters_of(path: Path) -> dict[str, Any]:
    """The flat parameter dict of a ROS parameter file (``/**`` or any node key), typed as rcl types it."""
    return {k: v for k, (v, _) in _lines_of(path).items()}


def _lines_of(path: Path) -> dict[str, tuple[Any, int]]:
    from .paramtypes import ValueTypeError, params_file

    try:
        return params_file(path)
    except ValueTypeError as exc:
        raise ScenarioError(str(exc)) from None


RUN_ONLY = {"use_sim_time"}


def load_scenario(name_or_path: str, overrides: dict[str, Any] | None = None,
                  sources: dict[str, str] | None = None) -> tuple[RigConfig, Path]:
    """Load and validate a scenario with ``overrides`` on top; returns the config and the file it came from.

    An error names where the bad value came from: the scenario file and line, or ``sources[name]`` for an
    override (e.g. ``--set outer.variable.range``, a sensor profile file), default ``override NAME``."""
    path = resolve(name_or_path)
    lines = {k: v for k, v in _lines_of(path).items() if k not in RUN_ONLY}
    try:
        base = RigConfig().with_values({k: v for k, (v, _) in lines.items()})
    except ParameterError as exc:
        line = lines.get(exc.name, (None, None))[1]
        raise ScenarioError(f"{path}{f':{line}' if line else ''}: {exc}") from None
    try:
        return base.with_values(dict(overrides or {})), path
    except ParameterError as exc:
        where = (sources or {}).get(exc.name) or (f"override {exc.name}" if exc.name in (overrides or {}) else None)
        if where and exc.name not in where:
            where = f"{where} ({exc.name})"
        if where:
            raise ScenarioError(f"{where}: {exc.reason}") from None
        # a check across parameters that names one the overrides did not set: say which overrides led there
        given = sorted({(sources or {}).get(k) or f"override {k}" for k in (overrides or {})})
        raise ScenarioError(f"{path} with {', '.join(given) or 'no overrides'}: {exc}") from None


PLANT_EVENT_TIMES = ("plant.stiffness_step_time", "plant.stiffness_degradation_start")


def pre_test_zero(name_or_path: str, overrides: dict[str, Any], seconds: float,
                  sources: dict[str, str] | None = None) -> dict[str, Any]:
    """``overrides`` with a pre-test zero of ``seconds`` before the scenario's programme.

    The programme starts then (``spectrum.start_time``); the run is as much longer (``duration`` stays the
    programme's), and the plant's own events (a stiffness change, degradation) move with the programme, so
    the case is the same test, zeroed first. The flow disturbance (eq. 40) stays on the bench's clock."""
    if not (seconds >= 0.0 and seconds < float("inf")):
        raise ScenarioError(f"a pre-test zero must be a finite time >= 0 s, got {seconds!r}")
    if "spectrum.start_time" in overrides:
        raise ScenarioError("give the pre-test zero once: --pre-test-zero or spectrum.start_time, not both")
    if seconds == 0.0:
        return dict(overrides)
    config, _ = load_scenario(name_or_path, overrides, sources)
    out = {**overrides, "spectrum.start_time": seconds, "duration": config.run.duration + seconds}
    for name in PLANT_EVENT_TIMES:
        value = getattr(config.plant, name.split(".", 1)[1])
        if value < float("inf"):
            out[name] = value + seconds
    return out


PROFILE_KINDS = ("sensors", "valve", "tuning")
TUNING_PARTS = ("observer", "inner", "estimator", "outer")  # what a tuning profile may set: the controllers
LABELS = {"sensors": "sensor", "valve": "valve", "tuning": "tuning"}


def profiles(kind: str = "sensors") -> list[str]:
    """Names of the profiles shipped in ``config/<kind>`` (kind: sensors, valve or tuning)."""
    names: set[str] = set()
    for d in config_dirs():
        names.update(p.stem for p in (d / kind).glob("*.yaml"))
    return sorted(names)


def _profile_file(kind: str, name_or_path: str) -> Path | None:
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or os.sep in name_or_path:
        return p if p.is_file() else None
    found = [f for f in (d / kind / f"{name_or_path}.yaml" for d in config_dirs()) if f.is_file()]
    return found[0] if found else None


def profile(kind: str, name_or_path: str) -> dict[str, Any]:
    """The flat values of a profile: a name from ``config/<kind>`` or a params file. A sensor or valve profile
    describes its hardware only (``sensors.*``, ``valve.*``); a tuning profile sets the controllers only."""
    label = LABELS[kind]
    p = _profile_file(kind, name_or_path)
    if p is None:
        if Path(name_or_path).suffix in (".yaml", ".yml") or os.sep in name_or_path:
            raise ScenarioError(f"{label} profile file '{name_or_path}' does not exist")
        raise ScenarioError(f"unknown {label} profile '{name_or_path}'; known: {', '.join(profiles(kind))}; "
                            "or give a path")
    values = {k: v for k, v in parameters_of(p).items() if k not in RUN_ONLY}
    allowed = TUNING_PARTS if kind == "tuning" else (kind,)
    for key in values:
        if key.partition(".")[0] not in allowed:
            hint = ("controller tuning goes in a tuning profile (config/tuning, --tuning)" if kind != "tuning" else
                    "a tuning profile sets only " + ", ".join(f"{part}.*" for part in TUNING_PARTS))
            raise ScenarioError(f"{label} profile '{p}' sets {key}: {hint}")
    return values


def auto_tuning(sensors: str | None, valve: str | None) -> list[str]:
    """The tuning profiles ``--tuning auto`` means: the shipped ones measured with the shipped sensor and valve
    profiles in use, config/tuning/<sensors>.yaml then config/tuning/valve-<valve>.yaml (each where it exists)."""
    names = []
    if sensors and _profile_file("sensors", sensors) is not None and sensors in profiles("sensors"):
        names.append(sensors)
    if valve and valve in profiles("valve"):
        names.append(f"valve-{valve}")
    return [n for n in names if n in profiles("tuning")]


def rig_profile(sensors: str | None = None, valve: str | None = None,
                tuning: list[str] | None = None) -> dict[str, Any]:
    """The flat values of a sensor profile, a valve profile and the tuning for them (``tuning`` None or
    ``["auto"]``: auto_tuning; ``["none"]``: the code defaults; else these names or files, in order)."""
    out: dict[str, Any] = {}
    for kind, name in (("sensors", sensors), ("valve", valve)):
        if name:
            out.update(profile(kind, name))
    for name in resolve_tuning(sensors, valve, tuning):
        out.update(profile("tuning", name))
    return out


def resolve_tuning(sensors: str | None, valve: str | None, tuning: list[str] | None) -> list[str]:
    """The tuning profiles a run uses (see rig_profile)."""
    names = list(tuning or ["auto"])
    if names == ["none"]:
        return []
    out: list[str] = []
    for name in names:
        out.extend(auto_tuning(sensors, valve) if name == "auto" else [name])
    return out


def sensor_profile(name_or_path: str) -> dict[str, Any]:
    """The flat ``sensors.*`` values of a profile (a name from config/sensors, or a params file)."""
    return profile("sensors", name_or_path)


def valve_profile(name_or_path: str) -> dict[str, Any]:
    """The flat ``valve.*`` (and matching ``inner.*``) values of a valve profile from config/valve."""
    return profile("valve", name_or_path)
