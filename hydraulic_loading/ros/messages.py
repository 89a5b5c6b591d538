"""Message types of the contract and builders for stamps and named-values JointStates."""

from __future__ import annotations

import importlib
from collections.abc import Sequence
from typing import Any

from builtin_interfaces.msg import Time
from sensor_msgs.msg import JointState


def message_class(type_name: str) -> Any:
    """'sensor_msgs/msg/JointState' -> the rclpy message class."""
    pkg, _, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.msg"), name)


def stamp(ns: int) -> Time:
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def named(names: Sequence[str], values: Sequence[float], ns: int) -> JointState:
    """A named-values JointState: name[i] <-> position[i]."""
    msg = JointState()
    msg.header.stamp = stamp(ns)
    msg.name = list(names)
    msg.position = [float(v) for v in values]
    return msg


def joint(name: str, position: float, ns: int) -> JointState:
    msg = JointState()
    msg.header.stamp = stamp(ns)
    msg.name = [name]
    msg.position = [float(position)]
    return msg
