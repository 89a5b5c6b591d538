"""``topics``: the hardware interface as a bridge to a driver in another process (a DAQ or EtherCAT driver, or
``bench_simulator`` started alone with ``pacing:=realtime``) that publishes the contract's sensor topics and takes
``/rig/valve_command``.

The sensor subscriptions are best effort (``SensorDataQoS``-compatible: they match a best-effort or a reliable
driver) with a short queue: a realtime controller wants the newest sample, not a backlog. ``read`` takes what
arrived and returns the newest sample whose four channels (x_p, F_1, P_A, P_B) all came, waiting for it when none
is new (the driver's samples time the loop), or no sample when nothing new is complete within two periods (a
missing sample for the supervisor). ``write`` publishes
the voltage stamped with the sample it answers.
"""

from __future__ import annotations

from typing import Any

from ..contract import VALVE_NAMES, sample_index, stamp_ns
from ..core.bench.plant import SensorSample
from ..hardware.interface import HardwareError, HardwareSample

CHANNELS = ("position", "force", "pressure_a", "pressure_b")


class TopicsHardware:
    """A SystemInterface over the contract's topics (its own node ``/rig/realtime_hardware``). The driver's
    samples time the loop (``paces_the_loop``): two free-running clocks at one rate would drift in phase."""

    paces_the_loop = True

    def __init__(self) -> None:
        self.node: Any = None
        self.period = 0.0
        self._slots: dict[int, dict[str, float]] = {}
        self._last_k = -1
        self._started_rclpy = False
        self.received = 0

    def configure(self, config: Any) -> None:
        import rclpy
        from geometry_msgs.msg import WrenchStamped
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
        from sensor_msgs.msg import FluidPressure, JointState

        from .messages import NamedValuesPublisher

        self.period = config.run.control_period
        if not rclpy.ok():
            rclpy.init()
            self._started_rclpy = True
        node = rclpy.create_node("realtime_hardware", namespace="rig")
        sensor = QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT, history=HistoryPolicy.KEEP_LAST, depth=5)
        self._subs = [
            (node.create_subscription(JointState, "joint_states", self._noop, sensor), "position",
             lambda m: m.position[0]),
            (node.create_subscription(WrenchStamped, "load_cell", self._noop, sensor), "force", lambda m: m.wrench.force.x),
            (node.create_subscription(FluidPressure, "pressure_a", self._noop, sensor), "pressure_a",
             lambda m: m.fluid_pressure),
            (node.create_subscription(FluidPressure, "pressure_b", self._noop, sensor), "pressure_b",
             lambda m: m.fluid_pressure),
        ]
        from .qos import for_topic

        self._valve = NamedValuesPublisher(node.create_publisher(JointState, "valve_command",
                                                                 for_topic("/rig/valve_command")), VALVE_NAMES)
        self.executor = SingleThreadedExecutor()  # serves only discovery-time waits; samples are taken directly
        self.executor.add_node(node)
        self.node = node

    @staticmethod
    def _noop(msg: Any) -> None:
        """Subscriptions are read by ``_take`` (no executor round trip on the control path)."""

    def _take(self) -> None:
        """Take every queued sensor message without waiting (what an executor's wait set would hand over, without
        its cost: one take per message)."""
        for sub, channel, value in self._subs:
            while True:
                with sub.handle:
                    got = sub.handle.take_message(sub.msg_type, sub.raw)
                if got is None:
                    break
                self._put(got[0], channel, value(got[0]))

    def wait_for_driver(self, timeout: float = 10.0) -> None:
        """Block until a driver publishes every sensor channel (before activate: discovery takes up to seconds)."""
        import time

        end = time.monotonic() + timeout
        while time.monotonic() < end:
            time.sleep(0.01)
            self._take()
            if self._slots and any(len(s) == len(CHANNELS) for s in self._slots.values()):
                return
        raise HardwareError(f"topics: no complete sensor sample on /rig within {timeout:g} s (is the driver running "
                            "in this ROS_DOMAIN_ID?)")

    def activate(self, t: float) -> None:
        if self.node is None:
            raise HardwareError("topics: activate() before configure()")
        self.wait_for_driver()
        self._slots.clear()

    def _put(self, msg: Any, channel: str, value: float) -> None:
        k = sample_index(stamp_ns(msg), self.period)
        if k <= self._last_k:
            return
        self.received += 1
        self._slots.setdefault(k, {})[channel] = float(value)

    def read(self, t: float) -> HardwareSample:
        """The newest complete sample; if none is new yet, wait for the next one up to two periods (the driver's
        clock times the loop), then report a missing sample."""
        import time

        self._take()
        done = [k for k, s in self._slots.items() if len(s) == len(CHANNELS)]
        if not done:
            give_up = time.perf_counter() + 2.0 * self.period
            while not done and time.perf_counter() < give_up:
                time.sleep(5e-5)  # a realtime loop must leave the CPU to the middleware's threads that deliver
                self._take()
                done = [k for k, s in self._slots.items() if len(s) == len(CHANNELS)]
        if not done:
            return HardwareSample(None, periods=1)
        k = max(done)
        s = self._slots[k]
        for old in [j for j in self._slots if j <= k]:
            del self._slots[old]
        periods = k - self._last_k if self._last_k >= 0 else 1
        self._last_k = k
        sample = SensorSample(k * self.period, s["position"], s["force"], s["pressure_a"], s["pressure_b"])
        return HardwareSample(sample, None, sample, periods)

    def write(self, t: float, voltage: float) -> None:
        if self.node is None:
            raise HardwareError("topics: write() before configure()")
        k = max(self._last_k, 0)
        self._valve.publish((voltage, 0.0, 0.0, 0.0, 0.0, 0.0), int(round(k * self.period * 1e9)))

    def deactivate(self, t: float) -> None:
        if self.node is None:
            return
        self.write(t, 0.0)  # valve null
        self.executor.shutdown(timeout_sec=0.1)
        self.node.destroy_node()
        self.node = None
        if self._started_rclpy:
            import rclpy

            rclpy.try_shutdown()
