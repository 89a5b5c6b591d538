"""Crash-tolerant recording: an MCAP journal written with the mcap library, flushed every 0.5 s.

After a SIGKILL everything up to the last flush is on disk; ``finalize`` (clean stop) and
``recover`` (after a crash) turn the journal into a rosbag2 directory through rosbags' Writer.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import BinaryIO

from mcap.writer import CompressionType, Writer

from .layout import TYPESTORE

JOURNAL_NAME = "recording.mcap"
FLUSH_PERIOD = 0.5


class JournalWriter:
    """``add(topic, msgtype, log_time_ns, raw_cdr)``; flushes to disk at least every 0.5 s."""

    def __init__(self, path: Path, qos: dict[str, str] | None = None) -> None:
        self.path = path
        self._fh: BinaryIO = path.open("xb")
        self._w = Writer(self._fh, compression=CompressionType.NONE, chunk_size=256 * 1024)
        self._w.start(profile="ros2", library="hydraulic_loading bag_recorder")
        self._channels: dict[str, int] = {}
        self._qos = qos or {}
        self._seq = 0
        self.counts: dict[str, int] = {}
        self._last_flush = time.monotonic()

    def channel(self, topic: str, msgtype: str) -> int:
        if topic not in self._channels:
            text = TYPESTORE.generate_msgdef(msgtype, ros_version=2)[0]
            sid = self._w.register_schema(name=msgtype, encoding="ros2msg", data=text.encode())
            self._channels[topic] = self._w.register_channel(
                topic=topic, message_encoding="cdr", schema_id=sid,
                metadata={"offered_qos_profiles": self._qos.get(topic, "")},
            )
            self.counts[topic] = 0
        return self._channels[topic]

    def add(self, topic: str, msgtype: str, log_time: int, data: bytes) -> None:
        cid = self._channels.get(topic) or self.channel(topic, msgtype)
        self._w.add_message(channel_id=cid, log_time=log_time, publish_time=log_time, data=data, sequence=self._seq)
        self._seq += 1
        self.counts[topic] += 1
        now = time.monotonic()
        if now - self._last_flush >= FLUSH_PERIOD:
            self.flush()

    def flush(self) -> None:
        """Close the current chunk and push it to the disk."""
        self._w.flush()
        self._fh.flush()
        self._last_flush = time.monotonic()

    def close(self) -> None:
        self._w.finish()
        self._fh.close()
