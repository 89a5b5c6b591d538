"""The operator channel in a node's shell: protection-relevant requests (reset, safety.* changes, a procedure's
hold / resume / end of step) taken from the
rig's console only (hydraulic_loading.operator), handed to the executor, every attempt logged and on /diagnostics."""

from __future__ import annotations

import queue
import threading
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.parameter import Parameter

from ..operator import Caller, OperatorServer, socket_path

LOCKED = ("operator lock: protection settings and reset come only from the rig's console "
          "(hydraulic-loading operator set NODE NAME VALUE, hydraulic-loading reset: the rig's user on its machine; "
          "docs/security.md)")


class OperatorChannelNode:
    """Mixed into RigNode (an rclpy Node with ``params``): ``start_operator_channel`` on the node holding safety.*."""

    operator: OperatorServer | None = None
    _operator_unlocked = False

    def start_operator_channel(self, serve: bool) -> None:
        self._operator_queue: queue.SimpleQueue[tuple[dict[str, Any], Caller, threading.Event, dict[str, Any]]] = (
            queue.SimpleQueue())
        if serve:
            from rclpy.clock import Clock, ClockType

            self.operator = OperatorServer(socket_path(self.get_fully_qualified_name()), self._on_operator_request)
            self.create_timer(0.05, self._serve_operator, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def on_reset(self, request: Any, response: Any) -> Any:
        """The std_srvs/Trigger ``~/reset`` service: clear the latched action (the trips stay in the history); under
        the operator lock only the operator channel may (``reset_latched``)."""
        if self.operator_locked:
            response.success, response.message = False, self.refuse_locked("reset", "a ROS client (~/reset)")
            return response
        response.success, response.message = self.reset_latched()
        self.record_operator("reset", "a ROS client (~/reset)", True, response.message)
        return response

    def close_operator_channel(self) -> None:
        if self.operator is not None:
            self.operator.close()
            self.operator = None

    @property
    def operator_locked(self) -> bool:
        """Protection settings and reset only from the operator channel (``safety.operator_lock``)."""
        safety = self.params.values.get("safety")
        return bool(safety is not None and safety.operator_lock)

    def reset_latched(self) -> tuple[bool, str]:
        """Clear the latched safety action; the node holding the protections overrides this."""
        return False, "this node holds no safety action"

    def procedure_request(self, what: str) -> tuple[bool, str]:
        """An operator's request to the running procedure (end_step, hold, resume); the node running it overrides."""
        return False, f"{self.get_name()} runs no procedure"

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
        elif action == "procedure":
            what = str(request.get("request"))
            ok, message = self.procedure_request(what)
            self.record_operator(f"procedure {what}", who, ok, message)
        else:
            return {"ok": False, "message": f"unknown action {action!r} (reset, set, procedure)"}
        return {"ok": ok, "message": message}

