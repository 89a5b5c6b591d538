"""RigNode: the common shell of the four nodes (parameters, sample bookkeeping, staged changes)."""

from __future__ import annotations

import queue
import threading
import time
from dataclasses import dataclass
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import ParameterEvent
from rclpy.node import Node
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.task import Future

from ..contract import PACING, sample_stamp_ns, topic
from ..core.config import PART_TYPES, RigConfig
from ..core.control.ramp import StagedChanges
from ..core.params import ParameterError, RunParams, get_leaf, leaves, param, renamed
from ..core.validation.envelope import check_tightening
from ..operator import Caller, OperatorServer, socket_path
from . import inprocess
from .inprocess import RigPublisher
from .params import NodeParameters
from .qos import for_topic, profile

NAMESPACE = "rig"
LOCKED = ("operator lock: protection settings and reset come only from the rig's console "
          "(hydraulic-loading operator set NODE NAME VALUE, hydraulic-loading reset: the rig's user on its machine; "
          "docs/security.md)")


@dataclass(frozen=True)
class NodeParams:
    """Parameters every node of the rig has."""

    pacing: str = param("lockstep", "lockstep: every step waits for its inputs; realtime: paced by the wall clock",
                        choices=PACING)
    parameter_ramp_time: float = param(0.05, "accepted numeric changes ramp linearly over this time (0: at once)", "s", 0.0, 10.0)
    watchdog_periods: int = param(20, "realtime: an input missing this many control periods is stale", "", 1, 10**6)
    watchdog_timeout: float = param(5.0, "lockstep: an input missing this long (wall clock) is stale", "s", 0.01, 600.0)


STARTUP_ONLY = {"run": ("control_period",), "node": ("pacing",), "inner": ("law",), "spectrum": ("start_time",)}
RIG_NAMES = frozenset(RigConfig().flat())  # every parameter of the rig (all parts), as the nodes name them


class RigNode(Node):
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
        self.create_subscription(ParameterEvent, "/parameter_events", self._on_peer_event, 1000)
        self._staged = StagedChanges(self.params.values)
        self._envelope = self.params.values.get("safety")  # the test's limits at its start: live, only tighter
        self.exit_code = 0
        self.finished: Future | None = None  # set by the process's main: completing it ends the spin
        self.operator: OperatorServer | None = None
        self._operator_unlocked = False
        self._operator_queue: queue.SimpleQueue[tuple[dict[str, Any], Caller, threading.Event, dict[str, Any]]] = (
            queue.SimpleQueue())
        if "safety" in parts:  # the node that holds the protections takes the operator's requests
            from rclpy.clock import Clock, ClockType

            self.operator = OperatorServer(socket_path(self.get_fully_qualified_name()), self._on_operator_request)
            self.create_timer(0.05, self._serve_operator, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._started = True

    # -- the operator channel -----------------------------------------------------------------
    @property
    def operator_locked(self) -> bool:
        """Protection settings and reset only from the operator channel (``safety.operator_lock``)."""
        safety = self.params.values.get("safety")
        return bool(safety is not None and safety.operator_lock)

    def reset_latched(self) -> tuple[bool, str]:
        """Clear the latched safety action; the node holding the protections overrides this."""
        return False, "this node holds no safety action"

    def refuse_locked(self, what: str, who: str) -> str:
        """Record a request the operator lock refused; the reason to answer with."""
        self.record_operator(what, who, False, LOCKED)
        return LOCKED

    def record_operator(self, what: str, who: str, accepted: bool, message: str) -> None:
        """Every protection-relevant attempt: logged and published on /diagnostics (so it is in the bag)."""
        text = f"operator: {what} from {who}: {'accepted' if accepted else 'refused'} ({message})"
        if accepted:
            self.get_logger().info(text)
        else:
            self.get_logger().warning(text)
        pub = getattr(self, "p_diag", None)
        if pub is None:
            return
        status = DiagnosticStatus(
            level=DiagnosticStatus.OK if accepted else DiagnosticStatus.WARN,
            name=f"operator: {self.get_name()}", hardware_id="rig", message=text,
            values=[KeyValue(key="request", value=what), KeyValue(key="from", value=who),
                    KeyValue(key="accepted", value=str(accepted).lower()), KeyValue(key="reason", value=message),
                    KeyValue(key="time", value=f"{self.get_clock().now().nanoseconds * 1e-9:.6f}")])
        arr = DiagnosticArray(status=[status])
        arr.header.stamp = self.get_clock().now().to_msg()
        pub.publish(arr)

    def _on_operator_request(self, request: dict[str, Any], caller: Caller) -> dict[str, Any]:
        """The channel's thread: hand the request to the executor and wait for its answer."""
        done, box = threading.Event(), {}
        self._operator_queue.put((request, caller, done, box))
        if not done.wait(30.0):
            return {"ok": False, "message": "the node did not take the request within 30 s (is it stopped?)"}
        return box["answer"]

    def _serve_operator(self) -> None:
        while True:
            try:
                request, caller, done, box = self._operator_queue.get_nowait()
            except queue.Empty:
                return
            try:
                box["answer"] = self._operator_action(request, caller)
            except Exception as exc:  # a bad request is an answer, never a dead node
                box["answer"] = {"ok": False, "message": f"{type(exc).__name__}: {exc}"}
            done.set()

    def _operator_action(self, request: dict[str, Any], caller: Caller) -> dict[str, Any]:
        action, who = request["action"], f"the operator channel, {caller}"
        if action == "reset":
            ok, message = self.reset_latched()
            self.record_operator("reset", who, ok, message)
        elif action == "set":
            name, value = request.get("name"), request.get("value")
            if not isinstance(name, str) or not self.has_parameter(name):
                return {"ok": False, "message": f"{self.get_name()} has no parameter {name!r}"}
            self._operator_unlocked = True
            try:
                result = self.set_parameters([Parameter(name, value=value)])[0]
            finally:
                self._operator_unlocked = False
            ok, message = result.successful, ("Set parameter successful" if result.successful else result.reason)
            self.record_operator(f"set {name} {value!r}", who, ok, message)
        else:
            return {"ok": False, "message": f"unknown action {action!r} (reset, set)"}
        return {"ok": ok, "message": message}

    def destroy_node(self) -> None:
        if self.operator is not None:
            self.operator.close()
            self.operator = None
        super().destroy_node()

    # -- parameters -------------------------------------------------------------------------
    def _cross_check(self, values: dict[str, Any]) -> None:
        """Startup-only names, then the checks that span the rig (the control period against the observer
        bandwidth and k_1 k_2, the damping floor, ...) on this node's values with the peers' newest ones."""
        if self._started:
            for part, names in STARTUP_ONLY.items():
                for n in names:
                    if part in values and get_leaf(values[part], n) != get_leaf(self.params.values[part], n):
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
        """A peer's accepted change: remember it for the checks that span the rig."""
        if event.node == self.get_fully_qualified_name() or not event.node.startswith("/" + NAMESPACE + "/"):
            return
        for p in (*event.new_parameters, *event.changed_parameters):
            if p.name in RIG_NAMES and p.name not in self._own:
                self._peers[p.name] = parameter_value_to_python(p.value)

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

