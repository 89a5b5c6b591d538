"""RigNode: the common shell of the four nodes (parameters, sample bookkeeping, staged changes)."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from rcl_interfaces.msg import ParameterEvent
from rclpy.node import Node
from rclpy.parameter import parameter_value_to_python
from rclpy.task import Future

from ..contract import PACING, sample_stamp_ns, topic
from ..core.config import PART_TYPES, RigConfig
from ..core.control.ramp import StagedChanges
from ..core.params import ParameterError, RunParams, get_leaf, leaves, param, renamed
from ..core.validation.envelope import check_tightening
from . import inprocess
from .inprocess import RigPublisher
from .operator_node import OperatorChannelNode
from .params import NodeParameters
from .qos import for_topic, profile

NAMESPACE = "rig"


@dataclass(frozen=True)
class NodeParams:
    """Parameters every node of the rig has."""

    pacing: str = param("lockstep", "lockstep: every step waits for its inputs; realtime: paced by the wall clock",
                        choices=PACING)
    parameter_ramp_time: float = param(0.05, "accepted numeric changes ramp linearly over this time (0: at once)", "s", 0.0, 10.0)
    watchdog_periods: int = param(20, "realtime: an input missing this many control periods is stale", "", 1, 10**6)
    watchdog_timeout: float = param(5.0, "lockstep: an input missing this long (wall clock) is stale", "s", 0.01, 600.0)


STARTUP_ONLY = {"run": ("control_period",), "node": ("pacing", "checkpoint_path", "resume_from"), "inner": ("law",),
                "spectrum": ("start_time",)}
RIG_NAMES = frozenset(RigConfig().flat())  # every parameter of the rig (all parts), as the nodes name them


class RigNode(OperatorChannelNode, Node):
    """Declares ``parts`` (+ NodeParams) as parameters; ``step_boundary(dt)`` applies staged changes."""

    def __init__(self, name: str, parts: dict[str, tuple[str, Any]], node_params: Any = None) -> None:
        super().__init__(name, namespace=NAMESPACE)
        self._started = False
        all_parts = {"run": ("", RunParams()), **parts, "node": ("", node_params or NodeParams())}
        own = {prefix + name for prefix, obj in all_parts.values() for name, _, _ in leaves(obj)}
        # the rest of the rig's configuration: what this node was started with (the same params file and -p
        # overrides as every node of the rig), then kept up to date from the peers' /parameter_events
        self._own = own
        for name in self._parameter_overrides:
            err = renamed(name)
            if err is not None:
                raise err
        self._peers: dict[str, Any] = {n: p.value for n, p in self._parameter_overrides.items()
                                       if n in RIG_NAMES and n not in own}
        self.params = NodeParameters(self, all_parts, self._cross_check)
        self._peer_clients: dict[str, Any] = {}
        self.create_subscription(ParameterEvent, "/parameter_events", self._on_peer_event, 1000)
        self._staged = StagedChanges(self.params.values)
        self._envelope = self.params.values.get("safety")  # the test's limits at its start: live, only tighter
        self.exit_code = 0
        self.finished: Future | None = None  # set by the process's main: completing it ends the spin
        self.start_operator_channel("safety" in parts)  # the node holding safety.* serves the operator channel
        self._started = True

    def destroy_node(self) -> None:
        self.close_operator_channel()
        super().destroy_node()

    # -- parameters -------------------------------------------------------------------------
    def _cross_check(self, values: dict[str, Any]) -> None:
        """Startup-only names, then the checks that span the rig (the control period against the observer
        bandwidth and k_1 k_2, the damping floor, ...) on this node's values with the peers' newest ones."""
        if self._started:
            for part, names in STARTUP_ONLY.items():
                for n in names:
                    if (part in values and hasattr(values[part], n.split(".")[0])
                            and get_leaf(values[part], n) != get_leaf(self.params.values[part], n)):
                        raise ParameterError(n, "can only be set at start (restart the node with the new value)")
            if "inner" in values and values["inner"].resolved_law != self.params.values["inner"].resolved_law:
                raise ParameterError("inner.valve_natural_frequency", "this change would switch inner.law auto from "
                                     f"{self.params.values['inner'].resolved_law} to {values['inner'].resolved_law}, "
                                     "which can only happen at start (restart the node with the new value)")
        if self._started and "safety" in values:
            old = self.params.values["safety"]
            changed = [n for n, _, v in leaves(values["safety"]) if v != get_leaf(old, n)]
            if changed and old.operator_lock and not self._operator_unlocked:
                raise ParameterError(f"safety.{changed[0]}", self.refuse_locked(f"set safety.{changed[0]}",
                                                                                "a ROS client"))
            check_tightening(self._envelope, values["safety"])
        flat = dict(self._peers)
        for part, obj in values.items():
            if part in PART_TYPES or part == "run":
                prefix = "" if part == "run" else part + "."
                flat.update({prefix + name: value for name, _, value in leaves(obj)})
        try:
            RigConfig().with_values(flat)
        except ParameterError as exc:
            owner = "" if exc.name in flat and exc.name not in self._peers else " (a value another node holds)"
            raise ParameterError(exc.name, f"{exc.reason}{owner}") from None

    def _on_peer_event(self, event: ParameterEvent) -> None:
        """A peer's accepted change, for the checks that span the rig. /parameter_events authenticates nobody, so
        the event only says which values to ask for: they are taken from the named node's own parameter service."""
        if event.node == self.get_fully_qualified_name() or not event.node.startswith("/" + NAMESPACE + "/"):
            return
        claimed = {p.name: parameter_value_to_python(p.value) for p in (*event.new_parameters, *event.changed_parameters)
                   if p.name in RIG_NAMES and p.name not in self._own}
        if not claimed:
            return
        from rclpy.parameter_client import AsyncParameterClient

        client = self._peer_clients.get(event.node)
        if client is None:
            client = self._peer_clients[event.node] = AsyncParameterClient(self, event.node)
        names = sorted(claimed)
        client.get_parameters(names).add_done_callback(lambda f: self._peer_values(event.node, names, claimed, f))

    def _peer_values(self, node: str, names: list[str], claimed: dict[str, Any], future: Future) -> None:
        """The named node's answer: its values are the ones held; an event it does not confirm is logged."""
        answer = future.result()
        if answer is None:
            return
        for name, value in zip(names, answer.values, strict=False):
            actual = parameter_value_to_python(value)
            if actual is None:  # the node has no such parameter
                continue
            if actual != claimed[name]:
                self.get_logger().warning(
                    f"/parameter_events said {node} set {name} = {claimed[name]!r}; the node holds {actual!r} "
                    "(a forged or stale event): its own value is used")
            self._peers[name] = actual

    def part(self, name: str) -> Any:
        return self.params.values[name]

    @property
    def period(self) -> float:
        return self.params.values["run"].control_period

    def step_boundary(self, dt: float) -> None:
        """Apply accepted parameter changes: numeric ones ramp, the rest switch now."""
        ramp_time = self.params.values["node"].parameter_ramp_time
        staged = self._staged
        for part, target in self.params.take_pending().items():
            staged.stage(part, target, ramp_time)
        if staged.ramps:
            for part, obj in staged.step(dt):
                self.apply_params(part, obj)

    # -- watchdog ---------------------------------------------------------------------------
    def start_watchdog(self, inputs: list[str]) -> None:
        """Watch ``inputs`` (mark each with ``input_seen``); ``on_stale(names)`` when some go stale."""
        from rclpy.clock import Clock, ClockType

        self._seen: dict[str, float | None] = dict.fromkeys(inputs)
        self._stale: list[str] = []
        self.create_timer(0.05, self._watchdog_tick, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def input_seen(self, name: str) -> None:
        self._seen[name] = time.monotonic()

    def _watchdog_tick(self) -> None:
        if any(v is None for v in self._seen.values()):
            return  # not all inputs have started yet
        p = self.part("node")
        timeout = p.watchdog_timeout if p.pacing == "lockstep" else p.watchdog_periods * self.period
        now = time.monotonic()
        stale = sorted(n for n, t in self._seen.items() if now - t > timeout)
        if stale != self._stale:
            self._stale = stale
            if stale:
                self.get_logger().error(f"stale inputs: {', '.join(stale)} (nothing for {timeout:g} s)")
            self.on_stale(stale)

    def on_stale(self, names: list[str]) -> None:
        """The node's defined action on stale inputs (default: the log above)."""

    def finish_process(self, code: int = 0) -> None:
        """End this process's spin (all nodes of a composed process stop together)."""
        self.exit_code = code
        if self.finished is not None and not self.finished.done():
            self.finished.set_result(code)

    def apply_params(self, part: str, obj: Any) -> None:
        """Hand a (ramped) parameter set to the core object it belongs to."""

    # -- topics -----------------------------------------------------------------------------
    @staticmethod
    def relative(topic_name: str) -> str:
        """/rig/x -> x (resolved in the node's namespace, so -r __ns:= moves the whole rig)."""
        prefix = "/" + NAMESPACE + "/"
        return topic_name[len(prefix):] if topic_name.startswith(prefix) else topic_name

    def pub(self, msg_type: Any, topic_name: str) -> Any:
        """A publisher of a contract topic; in a composed process it also delivers in-process (ros.inprocess)."""
        dds = self.create_publisher(msg_type, self.relative(topic_name), for_topic(topic_name))
        bus = inprocess.current()
        return RigPublisher(dds, topic_name, bus) if bus is not None and bus.local(topic_name) else dds

    def sub(self, msg_type: Any, topic_name: str, callback: Any) -> Any:
        """Subscribe to a contract topic: in-process if its publisher is in this process, else over DDS."""
        bus = inprocess.current()
        if bus is not None and bus.local(topic_name):
            bus.subscribe(topic_name, callback)
            return None
        return self.create_subscription(msg_type, self.relative(topic_name), callback, self.subscription_qos(topic_name))

    def subscription_qos(self, topic_name: str) -> Any:
        """The contract's QoS; in realtime pacing a sensor topic's ``realtime_qos`` (best effort: a driver with
        SensorDataQoS connects, and a lost sample is not waited for)."""
        t = topic(topic_name)
        if t.realtime_qos and self.params.values["node"].pacing == "realtime":
            return profile(t.realtime_qos)
        return for_topic(topic_name)

    def in_process_subscribers(self, topic_name: str) -> int:
        """Subscribers of ``topic_name`` in this process that the DDS graph does not show."""
        bus = inprocess.current()
        return bus.count(topic_name) if bus is not None else 0

    def stamp_ns(self, k: int) -> int:
        return sample_stamp_ns(k, self.period)

