"""bag_recorder: every contract topic (+ /parameter_events, /rosout) into a rosbag2 MCAP bag.

Raw (serialized) subscriptions with the contract's QoS, written to an MCAP journal with the mcap
library and flushed every 0.5 s (a SIGKILL loses at most that); on SIGINT/SIGTERM the journal is
turned into a rosbag2 directory with metadata.yaml through rosbags. Log times are on the run's sim
clock (a header stamp where the type has one, else the newest /clock). At start it asks every rig
node for its parameters (the parameter services `ros2 param` uses) and writes the run manifest into
the bag; later changes arrive as timestamped /parameter_events. It publishes on /rig/recorder_status
that it is ready (every recorded topic matched: the simulator waits for it before sample 0) and then
how far it got, which the simulator uses for flow control in lockstep, so a busy machine slows the run
instead of losing messages.
"""

from __future__ import annotations

import json
import struct
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from ..bags.encode import FIXED, encoder, has_stamp
from ..bags.finalize import recover
from ..bags.journal import JOURNAL_NAME, BackgroundJournal, JournalWriter
from ..bags.manifest import build_manifest, jsonable
from ..contract import RECORDER_NAMES, topics
from ..core.params import param
from ..ros import inprocess
from ..ros.messages import NamedValuesPublisher, message_class
from ..ros.params import NodeParameters
from ..ros.qos import profile
from ..ros.spin import STOP, init

RIG_NODES = ("bench_simulator", "impedance_controller", "rbf_observer", "position_controller")
EXTRA_TOPICS = {  # recorded beside the contract's topics (which include /diagnostics: each topic once)
    "/parameter_events": "rcl_interfaces/msg/ParameterEvent",
    "/rosout": "rcl_interfaces/msg/Log",
}
# what rcl offers on these (Jazzy): /rosout is transient-local with depth 1000, /parameter_events reliable
EXTRA_QOS = {
    "/parameter_events": {"reliability": "reliable", "durability": "volatile", "history": "keep_last", "depth": 1000},
    "/rosout": {"reliability": "reliable", "durability": "transient_local", "history": "keep_last", "depth": 1000},
}
_STAMP = struct.Struct("<iI")


@dataclass(frozen=True)
class RecorderParams:
    bag_path: str = param("", "the rosbag2 directory to write (must not exist)")
    status_every: int = param(100, "publish /rig/recorder_status each time this many samples further", "", 1, 10**6)
    manifest_timeout: float = param(10.0, "wait this long for the nodes' parameters for the manifest", "s", 0.1, 120.0)


class BagRecorder(Node):
    """``bag_path`` given: record there (the composed rig's recorder), else from the ``bag_path`` parameter;
    ``background_writer``: the journal is written by a child process (bags.journal.BackgroundJournal)."""

    def __init__(self, bag_path: str | None = None, background_writer: bool = False) -> None:
        overrides = [Parameter("bag_path", value=bag_path)] if bag_path else []
        super().__init__("bag_recorder", namespace="rig", parameter_overrides=overrides)
        self.params = NodeParameters(self, {"node": ("", RecorderParams())})
        p = self.params.values["node"]
        if not p.bag_path:
            raise ValueError("bag_path is required: -p bag_path:=/path/to/new_bag")
        self.bag = Path(p.bag_path)
        if self.bag.exists():
            raise ValueError(f"bag_path '{self.bag}' exists already: choose a new path")
        self.bag.mkdir(parents=True)
        qos_text = {t.name: json.dumps(profile_spec(t.qos)) for t in topics()}
        qos_text.update({name: json.dumps(spec) for name, spec in EXTRA_QOS.items()})
        journal = BackgroundJournal if background_writer else JournalWriter
        self.journal = journal(self.bag / JOURNAL_NAME, qos_text)
        self.counts: dict[str, int] = {}
        self._last_clock = 0
        self._last_sample = -1
        self._reported = -1  # the last sample reported on /rig/recorder_status
        self.subs = []
        for t in topics():
            if t.publisher == "bag_recorder":
                continue
            self._subscribe(t.name, t.type, profile(t.qos), stamped=has_stamp(t.type))
        for name, msgtype in EXTRA_TOPICS.items():
            qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
            self._subscribe(name, msgtype, qos, stamped=False)
        self.p_status = NamedValuesPublisher(
            self.create_publisher(JointState, "recorder_status", profile("control")), RECORDER_NAMES
        )
        self.p_status.msg.header.frame_id = self.get_fully_qualified_name()  # the simulator waits for the slowest
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(0.5, self.journal.flush, clock=steady)
        self._manifest_done = False
        self._manifest_t0 = time.monotonic()
        self._param_clients = {n: AsyncParameterClient(self, f"/rig/{n}") for n in RIG_NODES}
        self._answers: dict[str, dict[str, Any]] = {}
        self._pending: dict[str, Any] = {}
        self.create_timer(0.2, self.collect_manifest, clock=steady)
        self._expected = {t.name for t in topics() if t.publisher in RIG_NODES and not t.optional}
        self.create_timer(0.1, self.announce_ready, clock=steady)
        self.get_logger().info(f"recording into {self.bag}")

    def _subscribe(self, name: str, msgtype: str, qos: QoSProfile, stamped: bool) -> None:
        cls = message_class(msgtype)
        self.counts[name] = 0
        cb, record = self._callback(name, msgtype, stamped)
        bus = inprocess.current()
        if bus is not None and bus.local(name) and name in FIXED:  # composed with the rig: encode once, here
            bus.subscribe(name, encoder(name, msgtype, record))
            return
        self.subs.append(self.create_subscription(cls, name, cb, qos, raw=True))

    def _callback(self, name: str, msgtype: str, stamped: bool) -> tuple[Any, Any]:
        """(``cb(raw)``, ``record(log_time, raw)``). Log time on the run's clock: the message's own sim-time stamp
        where its type starts with a Header or a Time and a rig node stamps it (the contract topics); else the newest
        /clock at reception (/rosout, /parameter_events: rcl stamps those with wall time). The message itself is
        unchanged. ``record`` takes the log time from the caller (the in-process encoder has the stamp at hand)."""
        add, is_clock, is_valve = self.journal.add, name == "/clock", name == "/rig/valve_command"
        period_ns = [0]

        def cb(raw: bytes) -> None:
            if stamped:
                sec, nsec = _STAMP.unpack_from(raw, 4)  # the first field is a Time (after the CDR header)
                record(sec * 1_000_000_000 + nsec, raw)
            else:
                record(self._last_clock, raw)

        def record(t: int, raw: bytes) -> None:
            if is_clock:
                self._last_clock = t
            add(name, msgtype, t, raw)
            self.counts[name] += 1
            if is_valve:
                # sample k is stamped k T_s: the smallest positive valve stamp is sample 1's, i.e. T_s itself
                # (a topic delivers in order, so it comes before sample 2's); no parameter query, no fallback
                if t > 0 and (not period_ns[0] or t < period_ns[0]):
                    period_ns[0] = t
                self._last_sample = max(self._last_sample, round(t / period_ns[0]) if period_ns[0] else 0)
                # by progress, not by message count: after a sensor dropout the first command is far ahead
                if self._last_sample - self._reported >= self.params.values["node"].status_every:
                    self._reported = self._last_sample
                    self.p_status.publish((float(self._last_sample),), t)

        return cb, record

    def announce_ready(self) -> None:
        """Until /clock's first message arrives: once every recorded rig topic has a matched publisher, say so
        (recorder_status with last_sample -1); the simulator publishes sample 0 only after that, so nothing
        is lost at the start, /clock included."""
        if self._last_sample >= 0 or self.counts.get("/clock", 0) > 0:
            return
        by_topic = {sub.topic_name: sub for sub in self.subs}
        if all(by_topic[name].get_publisher_count() > 0 for name in self._expected if name in by_topic):
            self.p_status.publish((-1.0,), 0)

    # -- manifest ---------------------------------------------------------------------------
    def collect_manifest(self) -> None:
        """Ask each rig node for all its parameters (list, then get), without blocking the spin."""
        if self._manifest_done:
            return
        for node, client in self._param_clients.items():
            state = self._pending.get(node)
            if node in self._answers:
                continue
            if state is None:
                if client.services_are_ready():
                    self._pending[node] = ("list", client.list_parameters())
            elif state[0] == "list" and state[1].done():
                names = list(state[1].result().result.names)
                self._pending[node] = ("get", names, client.get_parameters(names))
            elif state[0] == "get" and state[2].done():
                names, values = state[1], state[2].result().values
                self._answers[node] = {
                    n: Parameter.from_parameter_msg(_msg(n, v)).value for n, v in zip(names, values, strict=True)
                }
        timed_out = time.monotonic() - self._manifest_t0 > self.params.values["node"].manifest_timeout
        if len(self._answers) == len(RIG_NODES) or timed_out:
            self.write_manifest(missing=[n for n in RIG_NODES if n not in self._answers])

    def write_manifest(self, missing: list[str]) -> None:
        sim = self._answers.get("bench_simulator", {})
        manifest = build_manifest(
            str(sim.get("scenario", "unknown")), "node_graph", str(sim.get("pacing", "unknown")),
            int(sim.get("plant.seed", 0)),
            {n: {k: jsonable(list(v) if isinstance(v, (list, tuple)) or hasattr(v, "tolist") else v) for k, v in p.items()}
             for n, p in self._answers.items()},
            {"nodes_not_answering": missing},
        )
        raw = serialize_message(String(data=json.dumps(manifest, default=str)))
        self.journal.add("/rig/run_manifest", "std_msgs/msg/String", self._last_clock, raw)
        self._manifest_done = True
        if missing:
            self.get_logger().warning(f"manifest written without the parameters of {', '.join(missing)}")

    def close(self) -> Path:
        if not self._manifest_done:
            self.write_manifest(missing=[n for n in RIG_NODES if n not in self._answers])
        self.journal.close()
        result = recover(self.bag)
        print(f"bag_recorder: wrote {result.bag} ({result.messages} messages)", file=sys.stderr)
        return result.bag


def profile_spec(name: str) -> dict[str, Any]:
    from ..contract import load_contract

    return load_contract()["qos"][name]


def _msg(name: str, value: Any) -> Any:
    from rcl_interfaces.msg import Parameter as ParameterMsg

    return ParameterMsg(name=name, value=value)


def main(args: list[str] | None = None) -> int:
    from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException

    init(args)
    try:
        node = BagRecorder()
    except (ValueError, InvalidParameterValueException, InvalidParameterTypeException) as exc:
        print(f"bag_recorder: {exc}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    recorder = node
    code = 0
    try:
        code = spin_and_keep([node])
    finally:
        recorder.close()
    return code


def spin_and_keep(nodes: list[Any]) -> int:
    """Spin like the rig nodes, but leave the node alive for ``close`` afterwards."""
    from rclpy.executors import ExternalShutdownException
    from rclpy.task import Future

    from ..ros.spin import make_executor

    ex = make_executor()
    for n in nodes:
        ex.add_node(n)
    never = Future()
    try:
        while rclpy.ok() and not STOP.is_set():
            ex.spin_until_future_complete(never, timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
