"""Reading bags (from the recorder or the offline runner): series, manifest, parameter events."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.highlevel import AnyReader

from ..contract import NAMED_VALUES, SERIES_TOPICS, topic
from ..core.control.procedure import status_from_fields
from ..series import SERIES_FIELDS
from .finalize import BagError
from .layout import TYPESTORE, FixedLayout


@dataclass
class BagContents:
    path: Path
    raw: dict[str, list[bytes]] = field(default_factory=dict)
    log_times: dict[str, list[int]] = field(default_factory=dict)
    types: dict[str, str] = field(default_factory=dict)
    manifest: dict[str, Any] = field(default_factory=dict)
    custom: dict[str, str] = field(default_factory=dict)

    def decoded(self, topic_name: str) -> list[Any]:
        return [TYPESTORE.deserialize_cdr(r, self.types[topic_name]) for r in self.raw.get(topic_name, [])]


def open_bag(path: Path, topics: set[str] | None = None) -> BagContents:
    """All raw messages of a bag (rosbag2 directory or bare .mcap), grouped by topic."""
    path = Path(path)
    if not path.exists():
        staged = path.with_name(path.name + ".recording")
        if (staged / "recording.mcap").is_file():  # a recorder killed while it finalised left its journal here
            raise BagError(f"no bag at '{path}', but an unfinished recording at '{staged}'; run "
                           f"`hydraulic-loading bag recover {path}` to turn it into the bag")
        raise BagError(f"no bag at '{path}'")
    if path.is_dir() and not (path / "metadata.yaml").is_file():
        if (path / "recording.mcap").is_file():
            raise BagError(f"'{path}' holds an unfinished recording; run `hydraulic-loading bag recover {path}` first")
        raise BagError(f"'{path}' is not a rosbag2 bag (no metadata.yaml)")
    out = BagContents(path)
    try:
        with AnyReader([path], default_typestore=TYPESTORE) as reader:
            if not reader.is2:
                raise BagError(f"'{path}' is a ROS 1 bag; this tool reads ROS 2 bags (rosbag2 or MCAP): convert it "
                               f"back with `rosbags-convert --src {path} --dst {path.with_suffix('')}_ros2`")
            conns = [c for c in reader.connections if topics is None or c.topic in topics]
            for c in conns:
                out.types[c.topic] = c.msgtype
                out.raw.setdefault(c.topic, [])
                out.log_times.setdefault(c.topic, [])
            # (rosbags reads every connection when given none: skip the loop then)
            for conn, t, raw in reader.messages(connections=conns) if conns else ():
                out.raw[conn.topic].append(bytes(raw))
                out.log_times[conn.topic].append(t)
            try:
                out.custom = dict(getattr(reader, "readers", [None])[0].metadata.get("custom_data") or {})
            except (AttributeError, IndexError, TypeError):
                out.custom = {}
    except BagError:
        raise
    except Exception as exc:  # rosbags raises several types for truncated/corrupt files
        raise BagError(f"cannot read bag '{path}': {exc}; if a recorder was killed, run `hydraulic-loading bag recover`") from None
    if out.raw.get("/rig/run_manifest"):
        out.manifest = json.loads(out.decoded("/rig/run_manifest")[0].data)
    elif "manifest" in out.custom:
        out.manifest = json.loads(out.custom["manifest"])
    return out


def _columns(bag: BagContents, topic_name: str) -> tuple[np.ndarray, np.ndarray]:
    """(stamp_ns, values) of one contract topic, vectorised where the layout is fixed."""
    raws = bag.raw.get(topic_name) or []
    msgtype = bag.types[topic_name]
    names = NAMED_VALUES.get(topic_name, ("piston",) if msgtype == "sensor_msgs/msg/JointState" else ())
    first = TYPESTORE.deserialize_cdr(raws[0], msgtype)
    if msgtype == "sensor_msgs/msg/JointState" and tuple(first.name) != tuple(names):
        raise BagError(f"{topic_name}: names {list(first.name)} differ from the contract's {list(names)}")
    n_values = len(names) if msgtype == "sensor_msgs/msg/JointState" else 1
    frame = first.header.frame_id if hasattr(first, "header") else ""
    layout = FixedLayout.probe(msgtype, n_values, names, frame)
    got = layout.decode(raws)
    if got is not None:
        return got
    from .layout import stamp_of, values_of

    msgs = [TYPESTORE.deserialize_cdr(r, msgtype) for r in raws]
    ns = np.array([s * 1_000_000_000 + n for s, n in (stamp_of(msgtype, m) for m in msgs)], dtype=np.int64)
    return ns, np.array([values_of(msgtype, m) for m in msgs], dtype=float)


def bag_series(bag: BagContents, period: float) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """SERIES_FIELDS arrays of the samples complete on every series topic, and what was lost."""
    optional = {"/rig/ground_truth"}  # a real rig has no ground truth: metrics then use the load cell
    missing = [t for t in SERIES_TOPICS if not bag.raw.get(t) and t not in optional]
    if missing:
        raise BagError(f"bag '{bag.path}' lacks the contract topics {', '.join(missing)}; was it recorded from the rig graph?")
    for t in SERIES_TOPICS:
        if t in bag.types and bag.types[t] != topic(t).type:
            raise BagError(f"bag '{bag.path}': {t} has type {bag.types[t]}, the contract says {topic(t).type}")
    cols = {}
    index_sets = []
    present_topics = [t for t in SERIES_TOPICS if bag.raw.get(t)]
    for t in present_topics:
        ns, vals = _columns(bag, t)
        k = np.rint(ns / (period * 1e9)).astype(np.int64)
        _, first = np.unique(k, return_index=True)  # a resent sample appears twice: keep the first
        cols[t] = (k[first], vals[first])
        index_sets.append(k[first])
    common = index_sets[0]
    for ks in index_sets[1:]:
        common = np.intersect1d(common, ks)
    n_expected = max(int(max(ks.max() for ks in index_sets)) + 1, 0)
    # samples missing on some topic: report them as gaps, analyse the longest gap-free stretch
    present = np.zeros(n_expected, dtype=bool)
    present[common] = True
    edges = np.flatnonzero(np.diff(np.concatenate(([1], present.astype(np.int8), [1]))))  # starts/ends of gaps
    gaps = [[float(a * period), float(b * period)] for a, b in zip(edges[::2], edges[1::2], strict=True)]
    if common.size:
        breaks = np.flatnonzero(np.diff(common) != 1)
        runs = np.split(common, breaks + 1)
        common = max(runs, key=len)

    def pick(t: str, j: int) -> np.ndarray:
        if t not in cols:
            return np.full(common.size, np.nan)
        k, vals = cols[t]
        return vals[np.searchsorted(k, common), j]

    gt, imp, est, valve = "/rig/ground_truth", "/rig/impedance_state", "/rig/state_estimate", "/rig/valve_command"
    series = {
        "time": common * period,
        "force_reference": pick("/rig/force_reference", 0), "force": pick("/rig/load_cell", 0),
        "measured_position": pick("/rig/joint_states", 0),
        "pressure_a": pick("/rig/pressure_a", 0), "pressure_b": pick("/rig/pressure_b", 0),
        "position": pick(gt, 0), "velocity": pick(gt, 1), "acceleration": pick(gt, 2), "load_pressure": pick(gt, 3),
        "stiffness_true": pick(gt, 5), "contact_position_true": pick(gt, 6),
        "raw_position_command": pick("/rig/position_command", 0),
        "feedforward_velocity": pick("/rig/position_command", 1),
        "feedforward_acceleration": pick("/rig/position_command", 2),
        "feedforward_jerk": pick("/rig/position_command", 3),
        "reference_position": pick(imp, 5), "force_error": pick(imp, 3), "force_error_rate": pick(imp, 4),
        "damping": pick(imp, 2), "stiffness_estimate": pick(imp, 0), "contact_position_estimate": pick(imp, 1),
        "in_contact": pick(imp, 6),
        "position_estimate": pick(est, 0), "velocity_estimate": pick(est, 1), "acceleration_estimate": pick(est, 2),
        "position_command": pick(valve, 3), "velocity_command": pick(valve, 4), "valve_voltage": pick(valve, 0),
        "valve_saturated": pick(valve, 2),
    }
    assert set(series) == set(SERIES_FIELDS)
    loss = {"samples_complete": int(common.size), "samples_seen": n_expected,
            "samples_lost": int(n_expected - common.size), "gaps_s": gaps,
            "analysed_s": [float(common[0] * period), float((common[-1] + 1) * period)] if common.size else None}
    return {f: np.asarray(series[f], dtype=float) for f in SERIES_FIELDS}, loss


def recorded_procedure(contents: Any) -> dict[str, Any] | None:
    """The last /rig/procedure_status of a bag as a dict (numbers as numbers, '' as None), with how many there were
    and the states it went through; None if the bag has none."""
    msgs = contents.decoded("/rig/procedure_status") if contents.raw.get("/rig/procedure_status") else []
    if not msgs:
        return None
    out = status_from_fields([(kv.key, kv.value) for kv in msgs[-1].values])
    out["statuses"] = len(msgs)
    out["cycle_records"] = len(contents.raw.get("/rig/cycle_records") or ())  # one per full cycle (/rig/cycle_records)
    out["level"] = int(msgs[-1].level)
    return out
