"""Every complete record of a damaged MCAP file: a journal torn by a crash, a bag cut short or with flipped bits.

The scan walks the file record by record (opcode, length, content), as the MCAP specification frames it, and never
trusts a length past the end of the file: a chunk cut short gives the records it holds up to the cut (a zstd chunk
is decompressed as far as its data go); a record that does not parse is skipped by its length; an impossible
record header (a flipped opcode or length) is passed over to the next offset where two plausible records follow
each other. A chunk whose CRC does not match keeps the records that parse, and is counted as damaged.
"""

from __future__ import annotations

import mmap
import struct
import zlib
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path
from typing import Any

from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.records import Channel, Message, Schema

MAGIC = b"\x89MCAP0\r\n"
_U64 = struct.Struct("<Q")
_MESSAGE = struct.Struct("<HIQQ")  # channel id, sequence, log time, publish time; the data follow
_KNOWN = frozenset(int(o) for o in Opcode)


@dataclass
class Salvaged:
    """What a scan found: schemas and channels by id, the messages in file order, and how damaged the file was."""

    schemas: dict[int, Any] = field(default_factory=dict)
    channels: dict[int, Any] = field(default_factory=dict)
    messages: list[Any] = field(default_factory=list)
    complete: bool = False  # the footer was reached and nothing was damaged
    damaged_chunks: int = 0  # cut short, CRC mismatch, or a record in them that did not parse
    skipped_bytes: int = 0  # passed over to find the next record after damage
    bad_records: int = 0  # framed records that did not parse (skipped)

    @property
    def damaged(self) -> bool:
        return bool(self.damaged_chunks or self.skipped_bytes or self.bad_records)


def salvage_file(path: Path) -> Salvaged:
    """Scan ``path`` (a complete, truncated or corrupted MCAP file)."""
    with path.open("rb") as fh:
        if path.stat().st_size == 0:
            return Salvaged()
        with mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ) as data:
            view = memoryview(data)
            try:
                return salvage(view)
            finally:
                view.release()


def salvage(data: memoryview | bytes) -> Salvaged:
    """Scan an MCAP byte string."""
    view = memoryview(data)
    out = Salvaged()
    try:
        start = len(MAGIC) if bytes(view[:len(MAGIC)]) == MAGIC else 0
        footer = _walk(view, start, out, top=True)
    finally:
        view.release()
    out.complete = footer and not out.damaged
    return out


def _walk(view: memoryview, pos: int, out: Salvaged, top: bool) -> bool:
    """The records of ``view`` from ``pos`` (the file, or a chunk's records); True if a footer was met. Returns
    early when damaged inside a chunk is all there is (``out`` counts what was passed over)."""
    n = len(view)
    footer = False
    while pos + 9 <= n:
        opcode = view[pos]
        end = pos + 9 + _U64.unpack_from(view, pos + 1)[0]
        if end > n:
            if top and opcode == Opcode.CHUNK:
                _chunk(view[pos + 9:], True, out)  # the file ends inside this chunk: what it holds so far
                return footer
            if opcode in _KNOWN and top:
                return footer  # the last record is cut short (a torn journal): nothing after it
            nxt = _resync(view, pos + 1)  # an impossible length (a flipped bit): find the next record
            out.skipped_bytes += nxt - pos
            pos = nxt
            continue
        body = view[pos + 9:end]
        if opcode == Opcode.CHUNK and top:
            _chunk(body, False, out)
        elif opcode in (Opcode.SCHEMA, Opcode.CHANNEL, Opcode.MESSAGE):
            _record(opcode, body, out)
        elif opcode == Opcode.FOOTER and top:
            footer = True
        elif opcode not in _KNOWN:
            out.bad_records += 1  # framed, but of no kind MCAP has: skipped by its length
        pos = end
    return footer


def _plausible(view: memoryview, pos: int) -> int | None:
    """The end of a plausible record at ``pos`` (a known opcode whose length stays in the file), or None."""
    if pos + 9 > len(view) or view[pos] not in _KNOWN:
        return None
    end = pos + 9 + _U64.unpack_from(view, pos + 1)[0]
    return end if end <= len(view) else None


def _resync(view: memoryview, start: int) -> int:
    """The next offset from ``start`` where a plausible record is followed by another (or by the end of the file)."""
    n = len(view)
    for p in range(start, n - 8):
        end = _plausible(view, p)
        if end is not None and (end == n or _plausible(view, end) is not None):
            return p
    return n


def _record(opcode: int, body: memoryview, out: Salvaged) -> bool:
    """Parse one schema, channel or message record into ``out``; False if it does not parse."""
    if opcode == Opcode.MESSAGE:  # the bulk of a file: parsed here (the mcap library's reader takes ~50 us each)
        if len(body) < _MESSAGE.size:
            out.bad_records += 1
            return False
        channel_id, sequence, log_time, publish_time = _MESSAGE.unpack_from(body, 0)
        out.messages.append(Message(channel_id=channel_id, log_time=log_time, data=bytes(body[_MESSAGE.size:]),
                                    publish_time=publish_time, sequence=sequence))
        return True
    stream = ReadDataStream(BytesIO(bytes(body)))
    try:
        if opcode == Opcode.SCHEMA:
            s = Schema.read(stream)
            out.schemas[s.id] = s
        elif opcode == Opcode.CHANNEL:
            c = Channel.read(stream)
            out.channels[c.id] = c
    except Exception:  # any malformed content: the record is skipped by its length
        out.bad_records += 1
        return False
    return True


def _chunk(body: memoryview, cut: bool, out: Salvaged) -> None:
    """The records of a chunk (``cut``: the file ends inside it)."""
    damaged = cut
    try:
        _start, _end, size, crc, clen = struct.unpack_from("<QQQII", body, 0)
        compression = bytes(body[32:32 + clen]).decode()
        rlen = _U64.unpack_from(body, 32 + clen)[0]
        raw = body[40 + clen:40 + clen + rlen]
        damaged = damaged or len(raw) < rlen
        if compression == "":
            records = bytes(raw)
        elif compression == "zstd":
            import zstandard

            records = zstandard.ZstdDecompressor().decompressobj().decompress(bytes(raw))
        elif compression == "lz4":
            import lz4.frame

            records = lz4.frame.decompress(bytes(raw))
        else:
            raise ValueError(f"unknown compression {compression!r}")
    except Exception:  # the chunk header itself is damaged or the data do not decompress
        out.damaged_chunks += 1
        return
    if not damaged and crc and len(records) == size and zlib.crc32(records) != crc:
        damaged = True
    before = out.skipped_bytes + out.bad_records
    _walk(memoryview(records), 0, out, top=False)
    if damaged or out.skipped_bytes + out.bad_records > before:
        out.damaged_chunks += 1
