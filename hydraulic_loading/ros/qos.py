"""QoS profiles named in msg_defs/contract.yaml."""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ..contract import load_contract, topic

_REL = {"reliable": ReliabilityPolicy.RELIABLE, "best_effort": ReliabilityPolicy.BEST_EFFORT}
_DUR = {"volatile": DurabilityPolicy.VOLATILE, "transient_local": DurabilityPolicy.TRANSIENT_LOCAL}


def profile(name: str) -> QoSProfile:
    """The contract's QoS profile ``name``."""
    spec = load_contract()["qos"][name]
    return QoSProfile(
        reliability=_REL[spec["reliability"]],
        durability=_DUR[spec["durability"]],
        history=HistoryPolicy.KEEP_LAST,
        depth=int(spec["depth"]),
    )


def for_topic(topic_name: str) -> QoSProfile:
    return profile(topic(topic_name).qos)
