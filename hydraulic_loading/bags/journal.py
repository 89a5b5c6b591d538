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


BATCH = 256  # messages a batch to the writer process (~20 steps of the rig: a crash of the rig loses at most that)


class BackgroundJournal:
    """JournalWriter's interface, the writing done in a child process (a core of its own): ``add`` only appends to a
    batch, which goes to the child through a pipe every ``BATCH`` messages and at every ``flush`` (the pipe blocks
    when the child falls behind: flow control, nothing is dropped). The child writes the same journal; if this
    process dies, the child sees the pipe close and finishes the journal with what it got. Used by the recorder
    composed with the rig, whose process runs the whole control loop on one core."""

    def __init__(self, path: Path, qos: dict[str, str] | None = None) -> None:
        import multiprocessing

        ctx = multiprocessing.get_context("spawn")  # a fresh interpreter: nothing of the parent's DDS threads
        self.path = path
        self._conn, child = ctx.Pipe()
        self._proc = ctx.Process(target=_write_journal, args=(child, path, qos or {}), name="journal-writer",
                                 daemon=True)
        self._proc.start()
        child.close()
        self._batch: list[tuple[str, str, int, bytes]] = []

    def add(self, topic: str, msgtype: str, log_time: int, data: bytes) -> None:
        batch = self._batch
        batch.append((topic, msgtype, log_time, data))
        if len(batch) >= BATCH:
            self._send()

    def _send(self) -> None:
        batch, self._batch = self._batch, []
        self._post("add", batch)

    def _post(self, what: str, payload: object) -> None:
        try:
            self._conn.send((what, payload))
        except OSError:  # BrokenPipeError included
            raise RuntimeError(f"the journal writer process ended (exit code {self._proc.exitcode}): the recording "
                               f"into {self.path} cannot go on; what it wrote is recoverable with `bag recover`") from None

    def flush(self) -> None:
        self._send()
        self._post("flush", None)

    def close(self, timeout: float = 60.0) -> None:
        """Send what is left, let the child finish the journal, wait for it (at most ``timeout``)."""
        if self._proc.is_alive():
            self._send()
            self._post("close", None)
            if self._conn.poll(timeout):
                self._conn.recv()  # the child's answer: the journal is closed
        self._proc.join(timeout)
        self._conn.close()
        if self._proc.exitcode != 0:
            raise RuntimeError(f"the journal writer process ended with code {self._proc.exitcode}: {self.path}")


def _write_journal(conn, path: Path, qos: dict[str, str]) -> None:
    """The child: write what arrives into a JournalWriter; at ``close`` or when the parent is gone, finish it."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C goes to the whole process group: the parent closes us
    journal = JournalWriter(path, qos)
    try:
        while True:
            try:
                what, payload = conn.recv()
            except EOFError:
                break  # the parent died: keep what came
            if what == "add":
                for topic, msgtype, log_time, data in payload:
                    journal.add(topic, msgtype, log_time, data)
            elif what == "flush":
                journal.flush()
            elif what == "close":
                break
    finally:
        journal.close()
    try:
        conn.send("closed")
    except (BrokenPipeError, OSError):
        pass
