"""The contract's fixed CDR layouts: one message encoded in place equals rosbags' own serialisation."""

import pytest

from hydraulic_loading.bags.layout import TYPESTORE, FixedLayout, build, values_of
from hydraulic_loading.contract import NAMED_VALUES, SERIES_TOPICS, topic


def _layout(name: str) -> tuple[str, tuple[str, ...], int, FixedLayout]:
    """(type, names, number of values, layout) of a contract topic with a fixed layout."""
    msgtype = "rosgraph_msgs/msg/Clock" if name == "/clock" else topic(name).type
    names = NAMED_VALUES.get(name, ("piston",) if msgtype == "sensor_msgs/msg/JointState" else ())
    n = 0 if name == "/clock" else (len(names) if msgtype == "sensor_msgs/msg/JointState" else 1)
    return msgtype, names, n, FixedLayout.probe(msgtype, n, names)


@pytest.mark.parametrize("name", [*SERIES_TOPICS, "/clock"])
def test_encode_one_equals_rosbags_serialisation(name):
    msgtype, names, n, layout = _layout(name)
    values = [0.1 * (i + 1) - 3.7e5 * i for i in range(n)]
    raw = layout.encode_one(12, 345_678_901, values)
    assert raw == bytes(TYPESTORE.serialize_cdr(build(msgtype, 12, 345_678_901, values, names), msgtype))
    msg = TYPESTORE.deserialize_cdr(raw, msgtype)
    assert values_of(msgtype, msg) == values


@pytest.mark.parametrize("name", [*SERIES_TOPICS, "/clock"])
def test_the_fast_packer_writes_what_encode_one_writes(name):
    _, _, n, layout = _layout(name)
    values = [0.5 * i - 3.25e-7 for i in range(n)]
    assert layout.packer()(12, 345_678_901, values) == layout.encode_one(12, 345_678_901, values)


def test_background_journal_writes_what_a_journal_writes(tmp_path):
    """The journal written by the child process holds every message in order (three full batches and a partial
    one); a writer that is gone is a clear error, not a silent loss."""
    from mcap.reader import make_reader

    from hydraulic_loading.bags.journal import BATCH, BackgroundJournal

    j = BackgroundJournal(tmp_path / "a.mcap")
    n = 3 * BATCH + 7
    for i in range(n):
        j.add("/rig/load_cell", "geometry_msgs/msg/WrenchStamped", i * 200_000, bytes([i % 256]) * 8)
    j.flush()
    j.close()
    with (tmp_path / "a.mcap").open("rb") as fh:
        got = [(m.log_time, m.data) for _, _, m in make_reader(fh).iter_messages()]
    assert got == [(i * 200_000, bytes([i % 256]) * 8) for i in range(n)]

    gone = BackgroundJournal(tmp_path / "b.mcap")
    gone._proc.kill()
    gone._proc.join(10)
    with pytest.raises(RuntimeError, match="journal writer process ended"):
        for i in range(2 * BATCH):
            gone.add("/clock", "rosgraph_msgs/msg/Clock", i, b"x" * 12)
