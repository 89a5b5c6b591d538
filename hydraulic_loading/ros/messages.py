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


def joint(name: str, position: float, ns: int) -> JointState:
    msg = JointState()
    msg.header.stamp = stamp(ns)
    msg.name = [name]
    msg.position = [float(position)]
    return msg


class StampedPublisher:
    """Publishes one reused message (no per-step construction): ``publish(ns, **setters)``.

    rclpy serialises at ``publish``, so mutating the same message object between calls is safe.
    """

    def __init__(self, publisher: Any, msg: Any) -> None:
        from ..contract import frame_of

        self.publisher = publisher
        self.msg = msg
        self._stamp = msg.header.stamp
        # a composed process's RigPublisher names its contract topic; a DDS publisher its resolved name
        name = publisher.topic if hasattr(publisher, "dds") else getattr(publisher, "topic_name", "")
        msg.header.frame_id = frame_of(name)  # the contract's frame (REP 105)

    def publish_stamped(self, ns: int) -> None:
        self._stamp.sec = ns // 1_000_000_000
        self._stamp.nanosec = ns % 1_000_000_000
        self.publisher.publish(self.msg)


class NamedValuesPublisher(StampedPublisher):
    """A named-values JointState publisher with a fixed name list."""

    def __init__(self, publisher: Any, names: Sequence[str]) -> None:
        msg = JointState()
        msg.name = list(names)
        msg.position = [0.0] * len(names)
        super().__init__(publisher, msg)

    def publish(self, values: Sequence[float], ns: int) -> None:
        self.msg.position = [float(v) for v in values]
        self.publish_stamped(ns)
