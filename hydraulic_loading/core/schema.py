"""The field helper every parameter dataclass uses: description, SI unit and range as metadata."""

from __future__ import annotations

from dataclasses import field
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
