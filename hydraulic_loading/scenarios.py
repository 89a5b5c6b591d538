"""Scenario files: ROS parameter files (``/**: ros__parameters:``) validated against the params schema."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

import yaml

from .core.params import ParameterError, RigConfig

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


def flatten(tree: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested maps -> dotted names, as the ROS parameter-file parser does."""
    out: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        else:
            out[name] = value
    return out


def parameters_of(path: Path) -> dict[str, Any]:
    """The flat parameter dict of a ROS parameter file (``/**`` or any node key)."""
    try:
        doc = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ScenarioError(f"{path}: malformed YAML: {exc}".splitlines()[0]) from None
    if not isinstance(doc, dict) or not doc:
        raise ScenarioError(f"{path}: expected a map with '/**: ros__parameters:'")
    flat: dict[str, Any] = {}
    for node_key, body in doc.items():
        if not isinstance(body, dict) or "ros__parameters" not in body or not isinstance(body["ros__parameters"], dict):
            raise ScenarioError(f"{path}: key '{node_key}' needs a 'ros__parameters:' map")
        flat.update(flatten(body["ros__parameters"]))
    return flat


RUN_ONLY = {"use_sim_time"}


def load_scenario(name_or_path: str, overrides: dict[str, Any] | None = None) -> tuple[RigConfig, Path]:
    """Load and validate a scenario; returns the config and the file it came from."""
    path = resolve(name_or_path)
    flat = {k: v for k, v in parameters_of(path).items() if k not in RUN_ONLY}
    flat.update(overrides or {})
    try:
        return RigConfig().with_values(flat), path
    except ParameterError as exc:
        raise ScenarioError(f"{path}: {exc}") from None


def sensor_profiles() -> list[str]:
    """Names of the sensor profiles shipped in ``config/sensors``."""
    names: set[str] = set()
    for d in config_dirs():
        names.update(p.stem for p in (d / "sensors").glob("*.yaml"))
    return sorted(names)


def sensor_profile(name_or_path: str) -> dict[str, Any]:
    """The flat ``sensors.*`` values of a profile (a name from config/sensors, or a params file)."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or os.sep in name_or_path:
        if not p.is_file():
            raise ScenarioError(f"sensor profile file '{p}' does not exist")
    else:
        found = [d / "sensors" / f"{name_or_path}.yaml" for d in config_dirs()]
        found = [f for f in found if f.is_file()]
        if not found:
            raise ScenarioError(f"unknown sensor profile '{name_or_path}'; known: {', '.join(sensor_profiles())}; "
                                "or give a path")
        p = found[0]
    return {k: v for k, v in parameters_of(p).items() if k not in RUN_ONLY}
