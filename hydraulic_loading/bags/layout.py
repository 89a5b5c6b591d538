"""Vectorised CDR encode/decode for the contract's fixed-layout messages, probed through rosbags.

rosbags serialises one probe message whose numeric fields hold unique sentinel values; where the
sentinels land in the bytes gives each field's offset. Every message of a topic with the same
names has the same length and layout, so a whole topic is decoded (or encoded) with numpy at
once instead of ~10 us of Python per message. A topic whose messages differ in length falls back
to rosbags' own deserialisation.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from rosbags.typesys import Stores, get_typestore

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)

_F64 = [1.0000000000000012e-250 * (i + 3.0) for i in range(32)]
_SEC, _NSEC = 0x5A5A5A01, 0x3C3C3C02


def _time(sec: int, nanosec: int) -> Any:
    return TYPESTORE.types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec)


def _header(sec: int, nanosec: int, frame_id: str = "") -> Any:
    return TYPESTORE.types["std_msgs/msg/Header"](stamp=_time(sec, nanosec), frame_id=frame_id)


def build(msgtype: str, sec: int, nanosec: int, values: Sequence[float], names: Sequence[str] = (),
          frame_id: str = "") -> Any:
    """A rosbags message of one of the contract's types with its numeric fields set from ``values``."""
    t = TYPESTORE.types
    h = _header(sec, nanosec, frame_id)
    if msgtype == "sensor_msgs/msg/JointState":
        empty = np.array([], dtype=np.float64)
        return t[msgtype](header=h, name=list(names), position=np.array(values, dtype=np.float64), velocity=empty, effort=empty)
    if msgtype == "geometry_msgs/msg/WrenchStamped":
        v3 = t["geometry_msgs/msg/Vector3"]
        wrench = t["geometry_msgs/msg/Wrench"](force=v3(x=values[0], y=0.0, z=0.0), torque=v3(x=0.0, y=0.0, z=0.0))
        return t[msgtype](header=h, wrench=wrench)
    if msgtype == "sensor_msgs/msg/FluidPressure":
        return t[msgtype](header=h, fluid_pressure=values[0], variance=0.0)
    if msgtype == "rosgraph_msgs/msg/Clock":
        return t[msgtype](clock=_time(sec, nanosec))
    raise KeyError(f"no fixed layout for {msgtype}")


def values_of(msgtype: str, msg: Any) -> list[float]:
    """The numeric fields ``build`` sets, read from a decoded message."""
    if msgtype == "sensor_msgs/msg/JointState":
        return [float(x) for x in msg.position]
    if msgtype == "geometry_msgs/msg/WrenchStamped":
        return [float(msg.wrench.force.x)]
    if msgtype == "sensor_msgs/msg/FluidPressure":
        return [float(msg.fluid_pressure)]
    if msgtype == "rosgraph_msgs/msg/Clock":
        return []
    raise KeyError(msgtype)


def stamp_of(msgtype: str, msg: Any) -> tuple[int, int]:
    st = msg.clock if msgtype == "rosgraph_msgs/msg/Clock" else msg.header.stamp
    return int(st.sec), int(st.nanosec)


@dataclass
class FixedLayout:
    """Byte offsets of the stamp and the numeric fields of one message type with given names."""

    msgtype: str
    length: int
    template: bytes
    sec_offset: int
    nsec_offset: int
    value_offsets: list[int]

    @classmethod
    def probe(cls, msgtype: str, n_values: int, names: Sequence[str] = (), frame_id: str = "") -> FixedLayout:
        data = bytes(TYPESTORE.serialize_cdr(build(msgtype, _SEC, _NSEC, _F64[:n_values], names, frame_id), msgtype))

        def find(pattern: bytes) -> int:
            i = data.find(pattern)
            if i < 0 or data.find(pattern, i + 1) >= 0:
                raise ValueError(f"{msgtype}: probe value not found exactly once")
            return i

        offsets = [find(struct.pack("<d", v)) for v in _F64[:n_values]]
        return cls(msgtype, len(data), data, find(struct.pack("<I", _SEC)), find(struct.pack("<I", _NSEC)), offsets)

    def packer(self) -> Any:
        """``pack(sec, nsec, values) -> bytes`` for one message: one struct write for the stamp and one for the values
        where they are contiguous (a JointState's position array), else one per value (encode_one)."""
        offs = self.value_offsets
        stamp = struct.Struct("<II") if self.nsec_offset == self.sec_offset + 4 else None
        contiguous = bool(offs) and offs == [offs[0] + 8 * i for i in range(len(offs))]
        if stamp is None or not (contiguous or not offs):
            return self.encode_one
        template, at, vals = self.template, self.sec_offset, struct.Struct("<" + "d" * len(offs))
        first = offs[0] if offs else 0

        def pack(sec: int, nsec: int, values: Sequence[float]) -> bytes:
            buf = bytearray(template)
            stamp.pack_into(buf, at, sec, nsec)
            if offs:
                vals.pack_into(buf, first, *values)
            return bytes(buf)

        return pack

    def encode(self, sec: np.ndarray, nsec: np.ndarray, values: np.ndarray) -> list[bytes]:
        """One serialised message per row: stamps (n,), values (n, n_values)."""
        n = len(sec)
        buf = np.tile(np.frombuffer(self.template, dtype=np.uint8), (n, 1))
        buf[:, self.sec_offset:self.sec_offset + 4] = np.asarray(sec, dtype="<u4").view(np.uint8).reshape(n, 4)
        buf[:, self.nsec_offset:self.nsec_offset + 4] = np.asarray(nsec, dtype="<u4").view(np.uint8).reshape(n, 4)
        vals = np.asarray(values, dtype="<f8").reshape(n, -1)
        for j, off in enumerate(self.value_offsets):
            buf[:, off:off + 8] = vals[:, j].copy().view(np.uint8).reshape(n, 8)
        return [row.tobytes() for row in buf]

    def encode_one(self, sec: int, nsec: int, values: Sequence[float]) -> bytes:
        """One serialised message (the in-process recorder's path: a few struct writes into the template)."""
        buf = bytearray(self.template)
        struct.pack_into("<I", buf, self.sec_offset, sec)
        struct.pack_into("<I", buf, self.nsec_offset, nsec)
        for off, v in zip(self.value_offsets, values, strict=True):
            struct.pack_into("<d", buf, off, v)
        return bytes(buf)

    def decode(self, raws: list[bytes]) -> tuple[np.ndarray, np.ndarray] | None:
        """(stamp_ns (n,), values (n, n_values)), or None if the messages do not all fit this layout."""
        if not raws or any(len(r) != self.length for r in raws):
            return None
        buf = np.frombuffer(b"".join(raws), dtype=np.uint8).reshape(len(raws), self.length)

        def col(off: int, width: int, dtype: str) -> np.ndarray:
            return np.ascontiguousarray(buf[:, off:off + width]).view(dtype).ravel()

        ns = col(self.sec_offset, 4, "<u4").astype(np.int64) * 1_000_000_000 + col(self.nsec_offset, 4, "<u4")
        vals = np.stack([col(o, 8, "<f8") for o in self.value_offsets], axis=1) if self.value_offsets else np.zeros((len(raws), 0))
        return ns, vals
