"""ROS parameters generated from the params dataclass metadata (one schema for YAML, ROS and docs).

Every field becomes a parameter with a ParameterDescriptor (description with unit, range). The
on-set callback is registered before declaring, so command-line and params-file values are
validated by the same checks as live changes. An accepted change is staged and handed to the node
at its next step boundary (``take_pending``); a rejected one returns the reason and changes nothing.
"""

from __future__ import annotations

from typing import Any

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
    SetParametersResult,
)

from ..core.params import ParameterError, coerce, get_leaf, leaves
from ..core.params import cross_check as check_part


def _ptype(default: Any) -> int:
    if isinstance(default, bool):
        return ParameterType.PARAMETER_BOOL
    if isinstance(default, int):
        return ParameterType.PARAMETER_INTEGER
    if isinstance(default, float):
        return ParameterType.PARAMETER_DOUBLE
    if isinstance(default, str):
        return ParameterType.PARAMETER_STRING
    if isinstance(default, tuple):
        if default and isinstance(default[0], str):
            return ParameterType.PARAMETER_STRING_ARRAY
        if default and isinstance(default[0], int) and not isinstance(default[0], bool):
            return ParameterType.PARAMETER_INTEGER_ARRAY
        return ParameterType.PARAMETER_DOUBLE_ARRAY
    raise TypeError(f"no ROS parameter type for {default!r}")


def descriptor(name: str, f: Any, default: Any) -> ParameterDescriptor:
    """ParameterDescriptor of one dataclass field: description (with unit and choices) and range."""
    meta = f.metadata
    text = meta.get("description", "")
    if meta.get("unit"):
        text += f" [{meta['unit']}]"
    if meta.get("choices"):
        text += f" (one of: {', '.join(meta['choices'])})"
    d = ParameterDescriptor(name=name, type=_ptype(default), description=text)
    low, high = meta.get("low"), meta.get("high")
    if low is not None and high is not None:
        if isinstance(default, int) and not isinstance(default, bool):
            d.integer_range = [IntegerRange(from_value=int(low), to_value=int(high), step=0)]
        elif isinstance(default, float):
            d.floating_point_range = [FloatingPointRange(from_value=float(low), to_value=float(high), step=0.0)]
    return d


def _ros_value(default: Any) -> Any:
    return list(default) if isinstance(default, tuple) else default


def _from_ros(value: Any, default: Any) -> Any:
    if isinstance(default, tuple):
        return tuple(value)
    return value


class NodeParameters:
    """Parts (name -> dataclass instance, with a ROS name prefix) declared on ``node``."""

    def __init__(self, node: Any, parts: dict[str, tuple[str, Any]], cross_check: Any = None) -> None:
        """``parts``: part -> (prefix, initial dataclass); ``cross_check(values)`` may raise ParameterError."""
        self.node = node
        self.values: dict[str, Any] = {part: obj for part, (_, obj) in parts.items()}
        self._prefix = {part: prefix for part, (prefix, _) in parts.items()}
        self._fields: dict[str, tuple[str, str, Any]] = {}  # ROS name -> (part, dotted name in the part, field)
        for part, (prefix, obj) in parts.items():
            for name, f, _ in leaves(obj):
                self._fields[prefix + name] = (part, name, f)
        self._cross_check = cross_check
        self._pending: dict[str, Any] = {}
        self.changes: list[tuple[str, Any]] = []
        self._declaring = True
        node.add_on_set_parameters_callback(self._on_set)
        for name, (part, leaf, f) in self._fields.items():
            default = get_leaf(self.values[part], leaf)
            node.declare_parameter(name, _ros_value(default), descriptor(name, f, default))
        # declaring staged the command-line values: they are the start values, not a change;
        # checks across fields run once all are declared (a params file sets them one by one)
        self.values.update(self._pending)
        self._pending.clear()
        self.changes.clear()
        self._declaring = False
        for part, obj in self.values.items():
            check_part(obj, self._prefix[part])
        if self._cross_check is not None:
            self._cross_check(self.values)

    def _candidate(self, params: list[Any]) -> dict[str, Any]:
        base = {**self.values, **self._pending}
        grouped: dict[str, dict[str, Any]] = {}
        for p in params:
            if p.name not in self._fields:
                continue
            part, leaf, _ = self._fields[p.name]
            grouped.setdefault(part, {})[leaf] = _from_ros(p.value, get_leaf(base[part], leaf))
        out = dict(base)
        for part, vals in grouped.items():
            out[part] = coerce(base[part], vals, prefix=self._prefix[part], check=not self._declaring)
        if self._cross_check is not None and not self._declaring:
            self._cross_check(out)
        return out

    def _on_set(self, params: list[Any]) -> SetParametersResult:
        try:
            cand = self._candidate(params)
        except ParameterError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        for part, obj in cand.items():
            if obj is not self.values[part] and obj != self.values[part]:
                self._pending[part] = obj
        for p in params:
            if p.name in self._fields:
                self.changes.append((p.name, p.value))
        return SetParametersResult(successful=True, reason="")

    def take_pending(self) -> dict[str, Any]:
        """Accepted changes since the last call (part -> new dataclass); call at a step boundary."""
        if not self._pending:
            return {}
        out, self._pending = self._pending, {}
        self.values.update(out)
        return out
