"""The field helper every parameter dataclass uses: description, SI unit and range as metadata."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import MISSING, Field, field, fields, is_dataclass, replace
from typing import Any


class ParameterError(ValueError):
    """A parameter value is invalid: ``name`` says which, the message says why and what to do."""

    def __init__(self, name: str, reason: str) -> None:
        super().__init__(f"{name}: {reason}")
        self.name = name
        self.reason = reason


def param(
    default: Any,
    description: str,
    unit: str = "",
    low: float | None = None,
    high: float | None = None,
    choices: tuple[str, ...] | None = None,
) -> Any:
    """A dataclass field with its description, unit and range (inclusive) as metadata."""
    meta = {"description": description, "unit": unit, "low": low, "high": high, "choices": choices}
    if isinstance(default, (list, tuple)):
        return field(default_factory=lambda: tuple(default), metadata=meta)
    return field(default=default, metadata=meta)


def group(cls: type, description: str) -> Any:
    """A dataclass field holding a nested parameter group (its parameters are named ``<field>.<name>``)."""
    return field(default_factory=cls, metadata={"group": True, "description": description})


def default_of(f: Field[Any]) -> Any:
    return f.default if f.default is not MISSING else f.default_factory()  # type: ignore[misc,operator]


def leaves(obj: Any, prefix: str = "") -> Iterator[tuple[str, Field[Any], Any]]:
    """(dotted name, field, value) of every parameter of a parameter dataclass (an instance, or a type: its
    defaults), nested groups flattened."""
    for f in fields(obj):
        value = default_of(f) if isinstance(obj, type) else getattr(obj, f.name)
        if f.metadata.get("group"):
            yield from leaves(value if not isinstance(obj, type) else type(value), prefix + f.name + ".")
        else:
            yield prefix + f.name, f, value


def get_leaf(obj: Any, name: str) -> Any:
    """The value of the dotted parameter ``name`` of ``obj``."""
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj


def replace_leaves(obj: Any, values: dict[str, Any]) -> Any:
    """A copy of ``obj`` with the dotted parameters in ``values`` replaced (no checks)."""
    direct: dict[str, Any] = {}
    nested: dict[str, dict[str, Any]] = {}
    for name, value in values.items():
        head, _, rest = name.partition(".")
        if rest:
            nested.setdefault(head, {})[rest] = value
        else:
            direct[head] = value
    for head, vals in nested.items():
        inner = getattr(obj, head)
        if not is_dataclass(inner):
            raise KeyError(name)
        direct[head] = replace_leaves(inner, vals)
    return replace(obj, **direct)
