"""A node that collects every sample of the contract's topics into series rows (for `run`)."""

from __future__ import annotations

from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node

from ..contract import SERIES_TOPICS, SeriesAssembler, topic, trip_of
from .messages import message_class
from .qos import for_topic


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

    def _cb(self, name: str) -> Any:
        def cb(msg: Any) -> None:
            self.assembler.add(name, msg)
        return cb

    def _on_diag(self, msg: DiagnosticArray) -> None:
        for st in msg.status:
            if st.hardware_id == "bench_simulator":
                self.diagnostics = {kv.key: kv.value for kv in st.values}
            elif st.name.startswith("safety: "):
                self.trips.append(trip_of({kv.key: kv.value for kv in st.values}))

