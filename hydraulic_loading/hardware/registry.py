"""Hardware interfaces by name: the built-in ones and a user's own through the ``hydraulic_loading.hardware``
entry-point group (a package declares ``[project.entry-points."hydraulic_loading.hardware"] mydaq = "pkg.mod:MyDaq"``;
the class is built with no arguments and configured with the rig's configuration)."""

from __future__ import annotations

from collections.abc import Callable
from importlib import import_module
from importlib.metadata import entry_points

from .interface import HardwareError, SystemInterface

ENTRY_POINT_GROUP = "hydraulic_loading.hardware"
BUILTIN = {
    "simulated": "hydraulic_loading.hardware.simulated:SimulatedHardware",
    "topics": "hydraulic_loading.ros.topics_hardware:TopicsHardware",
}


def _target(spec: str) -> Callable[[], SystemInterface]:
    module, _, attr = spec.partition(":")
    return getattr(import_module(module), attr)  # type: ignore[no-any-return]


def available() -> dict[str, str]:
    """Name -> ``module:attribute`` of every hardware interface (built-in first; an entry point may not shadow one)."""
    found = dict(BUILTIN)
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        found.setdefault(ep.name, ep.value)
    return found


def load(name: str) -> SystemInterface:
    """A new, unconfigured hardware interface of that name; an unknown name or a broken driver raises HardwareError."""
    known = available()
    if name not in known:
        raise HardwareError(f"unknown hardware interface {name!r} (known: {', '.join(sorted(known))}; a driver of "
                            f"one's own registers in the entry-point group {ENTRY_POINT_GROUP!r})")
    try:
        hw = _target(known[name])()
    except Exception as exc:  # a user's driver that fails to import or build
        raise HardwareError(f"hardware interface {name!r} ({known[name]}) could not be built: {exc}") from exc
    missing = [m for m in ("configure", "activate", "read", "write", "deactivate") if not callable(getattr(hw, m, None))]
    if missing:
        raise HardwareError(f"hardware interface {name!r} ({known[name]}) lacks {', '.join(missing)}")
    return hw
