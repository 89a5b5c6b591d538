"""What a bag says about its run: the configuration its manifest recorded, and the live parameter changes."""

from __future__ import annotations

from typing import Any

from ..core.config import RigConfig
from ..core.params import ParameterError
from .finalize import BagError

KNOWN = set(RigConfig().flat())


def config_from_manifest(manifest: dict[str, Any]) -> RigConfig:
    """The run's RigConfig from the parameters the manifest recorded (all nodes merged)."""
    if not manifest or "parameters" not in manifest:
        raise BagError("the bag has no run manifest: it was not written by bag_recorder or the offline runner")
    flat: dict[str, Any] = {}
    for params in manifest["parameters"].values():
        for k, v in params.items():
            if k in KNOWN:
                flat[k] = float(v) if v in ("inf", "-inf", "nan") else v
    try:
        return RigConfig().with_values(flat)
    except ParameterError as exc:
        raise BagError(f"the manifest's parameters are invalid: {exc}") from None


FIELD_BY_TYPE = {1: "bool_value", 2: "integer_value", 3: "double_value", 4: "string_value"}


def parameter_changes(contents: Any) -> list[dict[str, Any]]:
    """Parameter changes recorded on /parameter_events during the run: time, node, name, value."""
    from ..bags.layout import TYPESTORE

    out = []
    events = zip(contents.raw.get("/parameter_events", []), contents.log_times.get("/parameter_events", []), strict=True)
    for raw, t in events:
        ev = TYPESTORE.deserialize_cdr(raw, "rcl_interfaces/msg/ParameterEvent")
        for p in ev.changed_parameters:
            value = getattr(p.value, FIELD_BY_TYPE.get(p.value.type, "string_value"), None)
            out.append({"time_s": t * 1e-9, "node": ev.node, "name": p.name, "value": value})
    return out
