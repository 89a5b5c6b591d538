"""Recovery never loses what is on disk: every complete record of a torn or damaged journal or bag, no traceback."""

from __future__ import annotations

import random
import shutil
from pathlib import Path

import pytest
from mcap.stream_reader import StreamReader

from hydraulic_loading.bags.finalize import BagError, recover
from hydraulic_loading.bags.journal import JOURNAL_NAME, JournalWriter
from hydraulic_loading.bags.layout import TYPESTORE
from hydraulic_loading.bags.reader import open_bag
from hydraulic_loading.bags.salvage import salvage, salvage_file

N = 1200


def _journal(path: Path, n: int = N) -> bytes:
    """A recorder's journal: ``n`` std_msgs/String messages on two topics, a chunk closed every 100 (as the 0.5 s
    flush does), finished with its footer."""
    w = JournalWriter(path)
    string = TYPESTORE.types["std_msgs/msg/String"]
    for i in range(n):
        data = TYPESTORE.serialize_cdr(string(data=f"sample {i:05d}"), "std_msgs/msg/String")
        w.add("/a" if i % 2 else "/b", "std_msgs/msg/String", 1_000_000 * (i + 1), bytes(data))
        if i % 100 == 99:
            w.flush()
    w.close()
    return path.read_bytes()


def _reference(data: bytes) -> int:
    """Messages the mcap library's own record-by-record reader yields before the damage stops it."""
    import io

    n = 0
    try:
        for rec in StreamReader(io.BytesIO(data), skip_magic=False).records:
            n += type(rec).__name__ == "Message"
    except Exception:
        pass
    return n


def _inside_last_chunk(data: bytes) -> int:
    """An offset in the middle of the file's last chunk record (top level: opcode, u64 length, content)."""
    import struct

    pos, middle = 8, None
    while pos + 9 <= len(data):
        length = struct.unpack_from("<Q", data, pos + 1)[0]
        if data[pos] == 0x06:
            middle = pos + 9 + length // 2
        pos += 9 + length
    assert middle is not None
    return middle


@pytest.fixture(scope="module")
def journal(tmp_path_factory) -> bytes:
    return _journal(tmp_path_factory.mktemp("j") / JOURNAL_NAME)


def test_an_intact_journal_is_read_whole(journal):
    found = salvage(journal)
    assert len(found.messages) == N and found.complete and not found.damaged
    assert {c.topic for c in found.channels.values()} == {"/a", "/b"}


def test_every_cut_keeps_every_complete_record(journal):
    """120 cuts (seeded, anywhere in the file): never a traceback, never fewer messages than the mcap reader gets,
    more the later the cut, all of them before the summary section."""
    rng = random.Random(0)
    cuts = sorted(rng.randrange(0, len(journal)) for _ in range(120))
    last = 0
    for cut in cuts:
        found = salvage(journal[:cut])
        assert len(found.messages) >= _reference(journal[:cut]), cut
        assert len(found.messages) >= last, cut
        last = len(found.messages)
        # a message record is ~60 bytes: a cut loses at most the record it falls in
        got = [m.log_time for m in found.messages]
        assert got == sorted(got) and len(set(got)) == len(got)


def test_bit_flips_never_crash_and_lose_no_more_than_the_reader(journal):
    """120 single-bit flips (seeded): the scan goes on past the damage."""
    rng = random.Random(1)
    for _ in range(120):
        data = bytearray(journal)
        at = rng.randrange(len(data))
        data[at] ^= 1 << rng.randrange(8)
        found = salvage(bytes(data))
        assert len(found.messages) >= _reference(bytes(data)), at
        assert len(found.messages) >= N - 110, at  # at most the chunk the flip is in (100 messages)


def test_a_torn_journal_recovers_and_a_retry_after_an_interrupted_recovery_works(journal, tmp_path):
    bag = tmp_path / "run"
    bag.mkdir()
    (bag / JOURNAL_NAME).write_bytes(journal[: len(journal) // 2 + 37])
    res = recover(bag)
    assert res.truncated and 0 < res.messages < N
    assert sum(len(v) for v in open_bag(bag).raw.values()) == res.messages
    # a recovery interrupted after staging leaves NAME.recording: the next one finds it
    bag2 = tmp_path / "run2"
    staged = tmp_path / "run2.recording"
    staged.mkdir()
    (staged / JOURNAL_NAME).write_bytes(journal)
    assert recover(bag2).messages == N and not staged.exists()


def test_a_finished_bag_cut_short_is_recovered_from_its_directory(tmp_path):
    """A finished bag (rosbags' zstd chunks, a few MB of them) cut inside its last chunk: recovered from the bag
    directory or from its .mcap, with what the complete chunks hold (a zstd block cut in two gives nothing)."""
    n = 40_000
    bag = tmp_path / "done"
    bag.mkdir()
    _journal(bag / JOURNAL_NAME, n)
    whole = recover(bag)
    assert whole.messages == n and not whole.truncated
    mcap = next(bag.glob("*.mcap"))
    data = mcap.read_bytes()
    cut = data[: _inside_last_chunk(data)]
    for given in (bag, mcap):
        mcap = next(bag.glob("*.mcap"))
        mcap.write_bytes(cut)
        res = recover(given)
        assert _reference(cut) <= res.messages < n and res.messages > n // 4 and res.truncated, given
        assert (bag / "metadata.yaml").is_file() and len(list(bag.glob("*.mcap"))) == 1
        assert sum(len(v) for v in open_bag(bag).raw.values()) == res.messages


def test_nothing_to_recover_is_one_clear_line(tmp_path):
    with pytest.raises(BagError, match="nothing to recover"):
        recover(tmp_path / "none")
    empty = tmp_path / "empty.mcap"
    empty.write_bytes(b"")
    assert salvage_file(empty).messages == []
    shutil.rmtree(tmp_path)
