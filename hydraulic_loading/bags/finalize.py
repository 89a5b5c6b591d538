"""Journal (complete or truncated MCAP) -> rosbag2 directory (MCAP storage + metadata.yaml) via rosbags."""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.enums import CompressionFormat, CompressionMode

from .journal import JOURNAL_NAME
from .layout import TYPESTORE


class BagError(RuntimeError):
    """A bag is missing, unreadable or lacks what was asked; the message says what to do."""


@dataclass
class Finalized:
    bag: Path
    messages: int
    truncated: bool
    end_time_ns: int
    counts: dict[str, int]


def read_journal(path: Path) -> tuple[dict[int, Any], dict[int, Any], list[Any], bool]:
    """(schemas, channels, messages, truncated) from a complete, truncated or damaged MCAP file: every complete
    record (``salvage``); ``truncated`` unless the file ended with its footer and nothing was damaged."""
    from .salvage import salvage_file

    found = salvage_file(path)
    messages = [m for m in found.messages if m.channel_id in found.channels]
    return found.schemas, found.channels, messages, not found.complete


def write_bag(bag: Path, schemas: dict[int, Any], channels: dict[int, Any], messages: list[Any],
              custom: dict[str, str] | None = None) -> dict[str, int]:
    """A rosbag2 directory at ``bag`` (must not exist) holding ``messages`` in order."""
    w = Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP)
    w.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)  # zstd chunks: ~5x smaller
    for key, value in (custom or {}).items():
        w.set_custom_data(key, value)
    w.open()
    conns = {}
    counts: dict[str, int] = {}
    try:
        used = {m.channel_id for m in messages}
        for cid, ch in channels.items():
            if cid not in used or ch.schema_id not in schemas or ch.topic in counts:
                continue  # no empty connection (MCAP doctor flags one), none without its schema, one per topic
            try:
                conns[cid] = w.add_connection(ch.topic, schemas[ch.schema_id].name, typestore=TYPESTORE,
                                              offered_qos_profiles=qos_profiles(ch.metadata.get("offered_qos_profiles",
                                                                                                "")))
            except Exception:  # a damaged schema or topic name: that channel cannot be written
                continue
            counts[ch.topic] = 0
        for m in sorted(messages, key=lambda r: (r.log_time, r.sequence)):
            if m.channel_id in conns:
                w.write(conns[m.channel_id], m.log_time, m.data)
                counts[channels[m.channel_id].topic] += 1
    finally:
        w.close()
    mark_distro(bag)
    return counts


def mark_distro(bag: Path) -> None:
    """metadata.yaml says ``ros_distro: jazzy`` (rosbags writes its own name there)."""
    meta = bag / "metadata.yaml"
    meta.write_text(meta.read_text().replace("ros_distro: rosbags", "ros_distro: jazzy"))


def topic_qos(name: str) -> tuple[Any, ...]:
    """The offered QoS of a contract topic (``msg_defs/contract.yaml``), for a bag's connection."""
    from ..contract import load_contract, topic

    try:
        spec = load_contract()["qos"][topic(name).qos]
    except KeyError:
        return ()
    return qos_profiles(json.dumps(spec))


def qos_profiles(text: str) -> tuple[Any, ...]:
    """rosbag2's offered QoS of a topic from the contract's profile (JSON in the journal's channel metadata):
    a latched topic replays as transient-local. Empty when unknown (rosbag2 then uses its defaults)."""
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

    if not text:
        return ()
    try:
        spec = json.loads(text)
    except ValueError:
        return ()
    if not isinstance(spec, dict):  # a bag's own channel (rosbag2 writes its profiles as a list): its defaults
        return ()
    never = QosTime(sec=2147483647, nsec=4294967295)  # rosbag2's "infinite" duration
    return (Qos(
        history=QosHistory.KEEP_ALL if spec.get("history") == "keep_all" else QosHistory.KEEP_LAST,
        depth=int(spec.get("depth", 10)),
        reliability=QosReliability.BEST_EFFORT if spec.get("reliability") == "best_effort" else QosReliability.RELIABLE,
        durability=QosDurability.TRANSIENT_LOCAL if spec.get("durability") == "transient_local"
        else QosDurability.VOLATILE,
        deadline=never, lifespan=never, liveliness=QosLiveliness.AUTOMATIC, liveliness_lease_duration=never,
        avoid_ros_namespace_conventions=False),)


def manifest_of(schemas: dict[int, Any], channels: dict[int, Any], messages: list[Any]) -> dict[str, str]:
    """The run manifest (JSON on /rig/run_manifest) for the bag's custom data."""
    for m in messages:
        ch = channels.get(m.channel_id)
        if ch is not None and ch.topic == "/rig/run_manifest":
            msg: Any = TYPESTORE.deserialize_cdr(m.data, "std_msgs/msg/String")
            return {"manifest": str(msg.data)}
    return {}


def finalize(journal: Path, bag: Path) -> Finalized:
    """Write the rosbag2 bag ``bag`` from ``journal``; the journal is removed once the bag is complete."""
    if not journal.is_file():
        raise BagError(f"no recording at '{journal}'")
    schemas, channels, messages, truncated = read_journal(journal)
    if not channels:
        raise BagError(f"'{journal}' holds no channel: nothing was recorded (or it is not an MCAP file)")
    tmp = bag.with_name(bag.name + ".finalizing")
    if tmp.exists():
        shutil.rmtree(tmp)
    counts = write_bag(tmp, schemas, channels, messages, manifest_of(schemas, channels, messages))
    # rosbags names the storage file after the directory: rename both consistently
    (tmp / f"{tmp.name}.mcap").rename(tmp / f"{bag.name}.mcap")
    meta = (tmp / "metadata.yaml").read_text().replace(f"{tmp.name}.mcap", f"{bag.name}.mcap")
    (tmp / "metadata.yaml").write_text(meta)
    if bag.exists():
        shutil.rmtree(bag)
    tmp.rename(bag)
    end = max((m.log_time for m in messages), default=0)
    return Finalized(bag, len(messages), truncated, end, counts)


def find_journal(path: Path) -> Path:
    """What to recover at a bag path: PATH/recording.mcap (a recorder's journal), PATH.recording/ (a recovery that
    was interrupted), PATH itself (an .mcap file), or the one .mcap of a rosbag2 directory (a finished bag cut
    short or damaged)."""
    staged = path.with_name(path.name + ".recording")
    for cand in (path / JOURNAL_NAME, staged / JOURNAL_NAME, path):
        if cand.is_file() and cand.suffix == ".mcap":
            return cand
    for folder in (path, staged):
        files = sorted(folder.glob("*.mcap")) if folder.is_dir() else []
        if len(files) == 1:
            return files[0]
    raise BagError(f"nothing to recover at '{path}': no {JOURNAL_NAME} (a recorder's journal) and no single .mcap "
                   "file (a rosbag2 bag); give the bag directory or the .mcap file")


def recover(path: Path, out: Path | None = None) -> Finalized:
    """Turn what a killed recorder left at ``path`` into a readable bag (``out`` or ``path``)."""
    journal = find_journal(path)
    if out is not None:
        target = out
    elif journal.parent.name.endswith(".recording"):
        target = journal.parent.with_name(journal.parent.name[:-len(".recording")])
    elif journal.parent == path or journal.name == JOURNAL_NAME or (journal.parent / "metadata.yaml").is_file():
        target = journal.parent
    else:
        target = path.with_suffix("")
    if journal.parent == target:  # rewritten in place: the damaged files wait aside until the bag is complete
        staged = target.with_name(target.name + ".recording")
        if staged.exists():
            shutil.rmtree(staged)
        target.rename(staged)
        journal = staged / journal.name
    result = finalize(journal, target)
    if journal.parent.name.endswith(".recording"):
        shutil.rmtree(journal.parent, ignore_errors=True)
    return result


def dump_manifest(manifest: dict[str, Any]) -> str:
    return json.dumps(manifest, sort_keys=True, default=str)
