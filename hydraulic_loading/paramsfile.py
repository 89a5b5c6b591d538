"""Params files written so that rcl (and ``--params-file``) type every value back as it was (no rclpy here)."""

from __future__ import annotations

from typing import Any


def params_yaml(node: str, values: dict[str, Any]) -> str:
    """A params file of ``values`` keyed by the node's full name (``ros2 param dump``'s form), typed so that
    rcl and ``--params-file`` read every value back as the same type."""
    from .paramtypes import ros_literal

    tree: dict[str, Any] = {}
    for name, value in sorted(values.items()):
        *parts, leaf = name.split(".")
        d = tree
        for p in parts:
            d = d.setdefault(p, {})
        d[leaf] = value
    out = [f"{node}:", "  ros__parameters:"]

    def emit(d: dict[str, Any], indent: int) -> None:
        for k, v in d.items():
            if isinstance(v, dict):
                out.append(" " * indent + f"{k}:")
                emit(v, indent + 2)
            else:
                out.append(" " * indent + f"{k}: {ros_literal(v)}")

    emit(tree, 4)
    return "\n".join(out) + "\n"
