"""The topic contract (``msg_defs/contract.yaml``) and the series assembled from its messages.

No rclpy here: the recorder, the analysis of bags and the run tool share this, and a message
decoded by rosbags has the same attribute names as an rclpy one.
"""

from __future__ import annotations

import sys
from collections import namedtuple
from dataclasses import dataclass
from enum import StrEnum
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

from .series import SERIES_FIELDS


class Pacing(StrEnum):
    """How the bench paces the graph: lockstep (each step waits for its inputs; deterministic) or realtime
    (a wall-clock timer at T_s; a late command is not waited for)."""

    LOCKSTEP = "lockstep"
    REALTIME = "realtime"


PACING = tuple(p.value for p in Pacing)

@dataclass(frozen=True)
class Topic:
    name: str
    type: str  # e.g. sensor_msgs/msg/JointState
    publisher: str
    subscribers: tuple[str, ...]
    qos: str
    fields: dict[str, str]
    optional: bool = False
    realtime_qos: str | None = None  # the subscriptions' QoS in realtime pacing, where it differs (sensor data)
    names: tuple[str, ...] = ()  # a named-values JointState: its name[] (position[] holds the values)
    frame_id: str = ""  # header.frame_id (REP 105: a frame of config/rig.urdf; named values carry none)


def contract_path() -> Path:
    """msg_defs/contract.yaml in the source tree or an installed share dir."""
    here = Path(__file__).resolve().parent.parent / "msg_defs" / "contract.yaml"
    if here.is_file():
        return here
    installed = Path(sys.prefix) / "share" / "hydraulic_loading" / "msg_defs" / "contract.yaml"
    if installed.is_file():
        return installed
    import os

    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        cand = Path(prefix) / "share" / "hydraulic_loading" / "msg_defs" / "contract.yaml"
        if prefix and cand.is_file():
            return cand
    raise FileNotFoundError("msg_defs/contract.yaml not found in the source tree or the install")


@lru_cache(maxsize=1)
def load_contract() -> dict[str, Any]:
    doc = yaml.safe_load(contract_path().read_text())
    doc["topics"] = [
        Topic(t["name"], t["type"], t["publisher"], tuple(t.get("subscribers") or ()), t["qos"],
              dict(t.get("fields") or {}), bool(t.get("optional", False)), t.get("realtime_qos"),
              tuple(t.get("names") or ()), str(t.get("frame_id") or ""))
        for t in doc["topics"]
    ]
    return doc


def topics() -> list[Topic]:
    return load_contract()["topics"]


def topic(name: str) -> Topic:
    for t in topics():
        if t.name == name:
            return t
    raise KeyError(f"topic {name} is not in msg_defs/contract.yaml")


def frame_of(name: str) -> str:
    """The contract's header.frame_id of a topic ("" for one outside the contract)."""
    try:
        return topic(name).frame_id
    except KeyError:
        return ""


def published_by(node: str) -> list[Topic]:
    return [t for t in topics() if t.publisher == node]


def subscribed_by(node: str) -> list[Topic]:
    return [t for t in topics() if node in t.subscribers]


# the named-values topics and their names, from msg_defs/contract.yaml
NAMED_VALUES: dict[str, tuple[str, ...]] = {t.name: t.names for t in topics() if t.names}
GROUND_TRUTH_NAMES = NAMED_VALUES["/rig/ground_truth"]
IMPEDANCE_NAMES = NAMED_VALUES["/rig/impedance_state"]
ESTIMATE_NAMES = NAMED_VALUES["/rig/state_estimate"]
VALVE_NAMES = NAMED_VALUES["/rig/valve_command"]
RECORDER_NAMES = NAMED_VALUES["/rig/recorder_status"]
COMMAND_NAMES = NAMED_VALUES["/rig/position_command"]
CYCLE_NAMES = NAMED_VALUES["/rig/cycle_records"]
# one named tuple per named-values topic: read(msg, "/rig/valve_command").voltage, never a position in the list
RECORDS: dict[str, Any] = {
    name: namedtuple("".join(w.capitalize() for w in name.rsplit("/", 1)[1].split("_")), names)  # type: ignore[misc]
    for name, names in NAMED_VALUES.items()
}


def read(msg: Any, topic_name: str) -> Any:
    """A named-values message of ``topic_name`` as its named tuple (raises on a missing name)."""
    return RECORDS[topic_name](*named_values(msg, NAMED_VALUES[topic_name]))


def stamp_ns(msg: Any) -> int:
    """Header stamp in integer nanoseconds."""
    st = msg.header.stamp
    return int(st.sec) * 1_000_000_000 + int(st.nanosec)


def sample_index(ns: int, period: float) -> int:
    """k of the sample stamped t_k = k T_s (stamps are rounded to the nanosecond)."""
    return int(round(ns / (period * 1e9)))


def sample_stamp_ns(k: int, period: float) -> int:
    return int(round(k * period * 1e9))


CLOCK_PUBLISH_FREQUENCY = 1000.0  # Hz of sim time: the simulator's default clock_publish_frequency


def clock_tick(ns: int, frequency: float, last: int) -> int:
    """The /clock tick a sample stamped ``ns`` falls in at ``frequency`` (Hz) of sim time: /clock is published when
    it differs from ``last``, the tick published before. ``frequency`` 0 means every sample (and every resend)."""
    return ns // max(1, round(1e9 / frequency)) if frequency > 0.0 else last + 1


def named_values(msg: Any, names: tuple[str, ...]) -> tuple[float, ...]:
    """Values of a named-values JointState in the order ``names`` (raises on a missing name)."""
    got = dict(zip(msg.name, msg.position, strict=False))
    try:
        return tuple(float(got[n]) for n in names)
    except KeyError as exc:
        raise ValueError(f"named-values message lacks {exc.args[0]!r}; has {list(msg.name)}") from None


# which topics a complete series row needs
SERIES_TOPICS = (
    "/rig/joint_states", "/rig/load_cell", "/rig/pressure_a", "/rig/pressure_b", "/rig/ground_truth",
    "/rig/force_reference", "/rig/position_command", "/rig/impedance_state", "/rig/state_estimate", "/rig/valve_command",
)


class SeriesAssembler:
    """Collects contract messages by sample index and yields SERIES_FIELDS rows when complete."""

    def __init__(self, period: float) -> None:
        self.period = period
        self._parts: dict[int, dict[str, Any]] = {}
        self.rows: dict[int, tuple[float, ...]] = {}
        self.contiguous = 0  # rows 0..contiguous-1 are all complete
        self.newest = -1  # the newest complete row

    def add(self, topic_name: str, msg: Any) -> None:
        if topic_name not in SERIES_TOPICS:
            return
        k = sample_index(stamp_ns(msg), self.period)
        if k in self.rows:
            return
        parts = self._parts.setdefault(k, {})
        parts[topic_name] = msg
        if len(parts) == len(SERIES_TOPICS):
            self.rows[k] = self._row(k, parts)
            self.newest = max(self.newest, k)
            del self._parts[k]
            while self.contiguous in self.rows:
                self.contiguous += 1

    def _row(self, k: int, m: dict[str, Any]) -> tuple[float, ...]:
        gt = named_values(m["/rig/ground_truth"], GROUND_TRUTH_NAMES)
        imp = named_values(m["/rig/impedance_state"], IMPEDANCE_NAMES)
        est = named_values(m["/rig/state_estimate"], ESTIMATE_NAMES)
        valve = named_values(m["/rig/valve_command"], VALVE_NAMES)
        cmd = named_values(m["/rig/position_command"], COMMAND_NAMES[:4])
        row = {
            "time": k * self.period,
            "force_reference": m["/rig/force_reference"].wrench.force.x,
            "force": m["/rig/load_cell"].wrench.force.x,
            "measured_position": m["/rig/joint_states"].position[0],
            "pressure_a": m["/rig/pressure_a"].fluid_pressure,
            "pressure_b": m["/rig/pressure_b"].fluid_pressure,
            "position": gt[0], "velocity": gt[1], "acceleration": gt[2], "load_pressure": gt[3],
            "stiffness_true": gt[5], "contact_position_true": gt[6],
            "raw_position_command": cmd[0], "feedforward_velocity": cmd[1],
            "feedforward_acceleration": cmd[2], "feedforward_jerk": cmd[3],
            "reference_position": imp[5], "force_error": imp[3], "force_error_rate": imp[4], "damping": imp[2],
            "stiffness_estimate": imp[0], "contact_position_estimate": imp[1], "in_contact": imp[6],
            "position_estimate": est[0], "velocity_estimate": est[1], "acceleration_estimate": est[2],
            "position_command": valve[3], "velocity_command": valve[4], "valve_voltage": valve[0],
            "valve_saturated": valve[2],
        }
        return tuple(float(row[f]) for f in SERIES_FIELDS)

    def complete_rows(self) -> list[tuple[float, ...]]:
        """Rows 0..n-1 with no gap (stops at the first missing sample)."""
        return [self.rows[k] for k in range(self.contiguous)]

    def rows_in_order(self) -> list[tuple[float, ...]]:
        """Every complete row by sample index, gaps left where samples were skipped (realtime)."""
        return [self.rows[k] for k in sorted(self.rows)]

    def missing(self) -> int:
        """Samples seen partially but never completed."""
        return len(self._parts)


def trip_of(values: dict[str, str]) -> dict[str, Any]:
    """A safety trip from the KeyValues of its /diagnostics status, with the fields ``simulate`` reports."""
    def num(key: str) -> float:
        try:
            return float(values.get(key, "nan"))
        except ValueError:
            return float("nan")

    return {"time": num("time"), "source": values.get("source"), "value": num("value"), "bound": num("bound"),
            "action": values.get("action"), "cycles": num("cycles"), "message": values.get("message")}
