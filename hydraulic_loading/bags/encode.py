"""In-process messages to the CDR bytes a rosbag2 MCAP bag holds: the contract's fixed layout, probed once."""

from __future__ import annotations

from typing import Any

from ..contract import NAMED_VALUES, SERIES_TOPICS, frame_of

FIXED = (*SERIES_TOPICS, "/clock")  # the rig's topics with a fixed CDR layout (bags.layout)


def encoder(name: str, msgtype: str, record: Any) -> Any:
    """An in-process message -> its CDR bytes (the contract's fixed layout, probed once through rosbags) ->
    ``record(log_time, raw)``. A message that does not fit the layout (other names or length) is serialised by
    rosbags in full. (rclpy's serialize_message is not used: for a JointState it returns 8 bytes more than DDS
    sends, which rosbags refuses.)"""
    from .layout import TYPESTORE, FixedLayout, build, stamp_of, values_of

    names = list(NAMED_VALUES.get(name, ("piston",) if msgtype == "sensor_msgs/msg/JointState" else ()))
    n = 0 if msgtype == "rosgraph_msgs/msg/Clock" else (len(names) if msgtype == "sensor_msgs/msg/JointState" else 1)
    frame = frame_of(name)
    pack = FixedLayout.probe(msgtype, n, names, frame).packer()
    joint = msgtype == "sensor_msgs/msg/JointState"
    stamped = msgtype != "rosgraph_msgs/msg/Clock"

    def full(msg: Any) -> None:
        sec, nsec = stamp_of(msgtype, msg)
        values = values_of(msgtype, msg)
        got = msg.header.frame_id if stamped else ""
        if len(values) == n and (not joint or list(msg.name) == names) and got == frame:
            record(sec * 1_000_000_000 + nsec, pack(sec, nsec, values))
        else:
            raw = build(msgtype, sec, nsec, values, list(msg.name) if joint else (), got)
            record(sec * 1_000_000_000 + nsec, bytes(TYPESTORE.serialize_cdr(raw, msgtype)))

    if not joint:
        return full

    def encode_joint(msg: Any) -> None:  # the hot path: the named-values JointStates of the rig
        st, values = msg.header.stamp, msg.position
        if len(values) == n and msg.name == names and msg.header.frame_id == frame:
            sec, nsec = st.sec, st.nanosec
            record(sec * 1_000_000_000 + nsec, pack(sec, nsec, values))
        else:
            full(msg)

    return encode_joint


def has_stamp(msgtype: str) -> bool:
    """Whether a type's first field is a std_msgs/Header or a builtin_interfaces/Time (from its definition):
    then its stamp sits at a fixed offset, right after the 4-byte CDR encapsulation header."""
    from .layout import TYPESTORE

    first = TYPESTORE.fielddefs[msgtype][1][0][1]
    return first[0].name == "NAME" and first[1] in ("std_msgs/msg/Header", "builtin_interfaces/msg/Time")
