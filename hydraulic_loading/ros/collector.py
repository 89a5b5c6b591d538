"""A node that collects every sample of the contract's topics into series rows (for `run`).

Like the bag recorder it reports how far it got on /rig/recorder_status, so a lockstep simulator with a
``recorder_window`` waits for it instead of outrunning the topics' history (KEEP_LAST 1000): a collector
that falls behind (a busy machine) loses no sample."""

from __future__ import annotations

from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import JointState

from ..contract import RECORDER_NAMES, SERIES_TOPICS, SeriesAssembler, topic, trip_of
from ..core.control.procedure import status_from_fields
from .messages import NamedValuesPublisher, message_class
from .qos import for_topic

STATUS_EVERY = 100  # samples between two /rig/recorder_status messages (as the bag recorder's default)


class Collector(Node):
    def __init__(self, period: float, namespace: str = "/rig") -> None:
        super().__init__("run_collector", namespace=namespace)
        self.assembler = SeriesAssembler(period)
        self.diagnostics: dict[str, str] = {}
        self.trips: list[dict[str, Any]] = []
        self.subs = []
        for name in SERIES_TOPICS:
            cls = message_class(topic(name).type)
            self.subs.append(self.create_subscription(cls, name, self._cb(name), for_topic(name)))
        self.create_subscription(DiagnosticArray, "/diagnostics", self._on_diag, 10)
        self.procedure: dict[str, Any] | None = None  # the newest /rig/procedure_status (a procedure's run)
        self.create_subscription(DiagnosticStatus, "procedure_status", self._on_procedure,
                                 for_topic("/rig/procedure_status"))
        self.p_status = NamedValuesPublisher(
            self.create_publisher(JointState, "recorder_status", for_topic("/rig/recorder_status")), RECORDER_NAMES
        )
        self.p_status.msg.header.frame_id = self.get_fully_qualified_name()  # the simulator waits for the slowest
        self._reported = -1
        self._ready = self.create_timer(0.1, self._announce_ready, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _cb(self, name: str) -> Any:
        assembler = self.assembler

        def cb(msg: Any) -> None:
            assembler.add(name, msg)
            if assembler.newest - self._reported >= STATUS_EVERY:
                self._report()
        return cb

    def _report(self) -> None:
        # the newest complete sample: a sensor dropout leaves a gap that never completes
        self._reported = last = self.assembler.newest
        self.p_status.publish((float(last),), int(round(last * self.assembler.period * 1e9)))

    def _announce_ready(self) -> None:
        """Until the first sample: once every series topic has a matched publisher, say so (last_sample -1);
        a simulator with a recorder_window publishes sample 0 only after that."""
        if self.assembler.rows or self.assembler.missing():
            self._ready.cancel()
            return
        if all(sub.get_publisher_count() > 0 for sub in self.subs):
            self.p_status.publish((-1.0,), 0)

    def _on_procedure(self, msg: DiagnosticStatus) -> None:
        self.procedure = status_from_fields([(kv.key, kv.value) for kv in msg.values])

    def _on_diag(self, msg: DiagnosticArray) -> None:
        for st in msg.status:
            if st.hardware_id == "bench_simulator":
                self.diagnostics = {kv.key: kv.value for kv in st.values}
            elif st.name.startswith("safety: "):
                self.trips.append(trip_of({kv.key: kv.value for kv in st.values}))

