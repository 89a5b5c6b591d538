"""The bench simulator's publishers: the sensor samples, the ground truth, /clock and its /diagnostics."""

from __future__ import annotations

from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import FluidPressure, JointState

from ..contract import GROUND_TRUTH_NAMES, clock_tick
from ..ros.messages import NamedValuesPublisher, StampedPublisher, joint, stamp


class BenchPublishers:
    """What a hardware driver would publish, with the contract's QoS (``node.pub``)."""

    def __init__(self, node: Any) -> None:
        self.clock = node.pub(ClockMsg, "/clock")  # the contract's depth; composed: in-process to the time sources
        self._clock_msg = ClockMsg()
        self._clock_tick = -1  # the last /clock tick published (clock_publish_frequency)
        self.joint = StampedPublisher(node.pub(JointState, "/rig/joint_states"), joint("piston", 0.0, 0))
        self.force = StampedPublisher(node.pub(WrenchStamped, "/rig/load_cell"), WrenchStamped())
        self.pa = StampedPublisher(node.pub(FluidPressure, "/rig/pressure_a"), FluidPressure())
        self.pb = StampedPublisher(node.pub(FluidPressure, "/rig/pressure_b"), FluidPressure())
        self.truth = NamedValuesPublisher(node.pub(JointState, "/rig/ground_truth"), GROUND_TRUTH_NAMES)
        self.diag = node.create_publisher(DiagnosticArray, "/diagnostics", 10)

    def sample(self, ns: int, y: Any, g: Any, clock_frequency: float) -> None:
        """Sample ``y`` (None: a dropout, nothing on the sensor topics), the truth ``g`` and, at
        ``clock_frequency`` of sim time, /clock, all stamped ``ns``."""
        if y is not None:
            # the critical path first, in the order the controllers need it: x_p (the observer steps on it), the
            # pressures (the impedance and the position controller wait for them), then F_1 (the impedance
            # controller's last input); what only recorders and the nodes' clocks need comes after
            # (bench/graph_hops.py measures the hops)
            self.joint.msg.position = [y.position]
            self.joint.publish_stamped(ns)
            self.pa.msg.fluid_pressure = y.pressure_a
            self.pa.publish_stamped(ns)
            self.pb.msg.fluid_pressure = y.pressure_b
            self.pb.publish_stamped(ns)
            self.force.msg.wrench.force.x = y.force
            self.force.publish_stamped(ns)
        self.truth.publish(
            (g.position, g.velocity, g.acceleration, g.load_pressure, g.force, g.stiffness, g.contact_position), ns,
        )
        tick = clock_tick(ns, clock_frequency, self._clock_tick)
        if tick != self._clock_tick:  # each /clock costs every sim-time node a callback (bench/graph_hops.py)
            self._clock_tick = tick
            clock = self._clock_msg.clock
            clock.sec, clock.nanosec = ns // 1_000_000_000, ns % 1_000_000_000
            self.clock.publish(self._clock_msg)

    def diagnostics(self, ok: bool, message: str, values: list[tuple[str, str]], ns: int) -> None:
        st = DiagnosticStatus(level=DiagnosticStatus.OK if ok else DiagnosticStatus.WARN, name="bench_simulator: pacing",
                              hardware_id="bench_simulator", message=message,
                              values=[KeyValue(key=k, value=v) for k, v in values])
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = stamp(ns)
        self.diag.publish(arr)
