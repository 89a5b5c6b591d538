"""realtime_controller: the control stages in one fixed-rate loop on a hardware interface, with a ROS 2 shell.

The loop (realtime.loop.FixedRateLoop) runs in a process of its own (realtime.process: no ROS there, SCHED_FIFO where
the OS permits) reading and writing the hardware interface named by ``hardware`` (simulated, topics, or a driver's
entry point). This node is its shell: it holds the whole rig's configuration, so every parameter is checked against
all the others in one place, and sends each accepted change to the loop, which ramps it in at a step boundary. Off
the critical path it publishes the loop's newest tick on the contract's topics at ``monitor_rate``, the loop's
statistics on /diagnostics once a second, and the latched /rig/safety_status; with ``bag_path`` the loop writes the
run as a bag when it ends. ``~/reset`` clears a latched safety action. Exit codes: 0 completed, 3 ended early
(a safety stop, a hardware error, the loop process died), 5 completed under a latched hold or unload.
"""

from __future__ import annotations

import os
import sys
from collections import deque
from dataclasses import dataclass
from typing import Any

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from rclpy.clock import Clock, ClockType
from sensor_msgs.msg import FluidPressure, JointState
from std_srvs.srv import Trigger

from ..contract import COMMAND_NAMES, ESTIMATE_NAMES, VALVE_NAMES
from ..core.config import PART_TYPES, RigConfig
from ..core.params import (
    ParameterError,
)
from ..jsonio import dumps
from ..realtime.loop import LoopParams, ShellParams
from ..realtime.process import Snapshot, loop_process, unframe
from ..ros.messages import NamedValuesPublisher, StampedPublisher, joint
from ..ros.node import NodeParams, RigNode
from ..ros.qos import for_topic
from ._main import run_nodes

STARTUP = ("hardware", "bag_path")


@dataclass(frozen=True)
class RealtimeNodeParams(NodeParams, ShellParams):
    """Every node's parameters and the realtime controller's own (realtime.loop.ShellParams)."""


class RealtimeController(RigNode):
    def __init__(self) -> None:
        parts: dict[str, Any] = {k: cls() for k, cls in PART_TYPES.items()}  # every part of the rig, one authority
        parts["realtime"] = LoopParams()
        super().__init__("realtime_controller", {k: (k + ".", v) for k, v in parts.items()}, RealtimeNodeParams())
        config = RigConfig(run=self.part("run"), **{k: self.part(k) for k in PART_TYPES})
        node = self.part("node")
        import multiprocessing as mp

        ctx = mp.get_context("spawn")  # a fresh interpreter: no ROS, no lock shared with this executor
        self.conn, child = ctx.Pipe()
        monitor_r, monitor_w = ctx.Pipe(duplex=False)
        every = max(1, int(round(1.0 / (node.monitor_rate * self.period))))
        self.proc = ctx.Process(target=loop_process, name="realtime_loop", daemon=True,
                                args=(config, node.hardware, self.part("realtime"), child, monitor_w, every,
                                      node.parameter_ramp_time, node.bag_path))
        self.proc.start()
        child.close()
        monitor_w.close()
        self._monitor = monitor_r
        os.set_blocking(monitor_r.fileno(), False)
        self._frames = bytearray()
        self.snapshot: Snapshot | None = None
        self.trips: list[dict[str, Any]] = []
        self.action = "none"
        self.result: dict[str, Any] | None = None
        self._window: deque[tuple[float, float]] = deque(maxlen=max(1, int(round(1.0 / self.period))))
        # through the topics bridge the sensor topics and the valve command are the driver's and the bridge's own:
        # the shell neither copies them nor holds a publisher there (a driver would take a copy of an older command
        # for a new one, and count the idle publisher as a controller)
        self._own_io = node.hardware != "topics"
        if self._own_io:
            self.p_joint = StampedPublisher(self.pub(JointState, "/rig/joint_states"), joint("piston", 0.0, 0))
            self.p_force = StampedPublisher(self.pub(WrenchStamped, "/rig/load_cell"), WrenchStamped())
            self.p_pa = StampedPublisher(self.pub(FluidPressure, "/rig/pressure_a"), FluidPressure())
            self.p_pb = StampedPublisher(self.pub(FluidPressure, "/rig/pressure_b"), FluidPressure())
            self.p_valve = NamedValuesPublisher(self.pub(JointState, "/rig/valve_command"), VALVE_NAMES)
        self.p_cmd = NamedValuesPublisher(self.pub(JointState, "/rig/position_command"), COMMAND_NAMES)
        self.p_est = NamedValuesPublisher(self.pub(JointState, "/rig/state_estimate"), ESTIMATE_NAMES)
        self.p_ref = StampedPublisher(self.pub(WrenchStamped, "/rig/force_reference"), WrenchStamped())
        self.p_status = self.create_publisher(DiagnosticStatus, "safety_status", for_topic("/rig/safety_status"))
        self.p_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.create_service(Trigger, "~/reset", self.on_reset)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0 / node.monitor_rate, self.poll, clock=steady)
        self.create_timer(1.0, self.publish_diagnostics, clock=steady)
        self.get_logger().info(f"realtime controller: {self.part('run').scenario}, period "
                               f"{self.period * 1e3:g} ms, {self.part('run').duration:g} s on {node.hardware} hardware "
                               f"(loop process {self.proc.pid})")

    def _cross_check(self, values: dict[str, Any]) -> None:
        super()._cross_check(values)
        if self._started and "node" in values:
            for name in STARTUP:
                if getattr(values["node"], name) != getattr(self.params.values["node"], name):
                    raise ParameterError(name, "can only be set at start (restart the node with the new value)")

    def _send(self, msg: tuple[Any, ...]) -> None:
        try:
            self.conn.send(msg)
        except (BrokenPipeError, OSError):
            pass  # the loop has ended: poll() reports how

    # -- the executor: forward changes, take the loop's ticks, publish --------------------------
    def poll(self) -> None:
        for part, obj in self.params.take_pending().items():  # accepted (checked against the whole rig)
            self._send(("params", part, obj))
        try:
            while True:
                chunk = os.read(self._monitor.fileno(), 65536)
                if not chunk:
                    break
                self._frames += chunk
        except BlockingIOError:
            pass
        for snap in unframe(self._frames):
            self._take(snap)
        try:
            while self.conn.poll():
                kind, body = self.conn.recv()
                if kind == "done":
                    self.result = body
        except (EOFError, OSError):
            if self.result is None:
                self.result = {"realtime": {"stop_reason": f"the loop process died (exit code {self.proc.exitcode})"},
                               "trips": self.trips, "safety_action": self.action}
        if self.result is not None:
            self._finish()
        elif self.snapshot is not None:
            self.publish_monitor(self.snapshot)

    def _take(self, snap: Snapshot) -> None:
        self.snapshot = snap
        self._window.extend(zip(snap.latency, snap.lateness, strict=True))
        new = snap.trips
        self.trips.extend(new)
        changed = snap.action != self.action or bool(new)
        self.action = snap.action
        for tr in new:
            text = f"safety trip: {tr['message']} -> {tr['action']} (t = {tr['time']:.4f} s)"
            if tr["action"] == "indicate":
                self.get_logger().warning(text)
            else:
                self.get_logger().error(text)
        if changed or snap.k == 0:
            self.publish_status()

    def publish_monitor(self, snap: Snapshot) -> None:
        """The loop's newest tick on the contract's topics (through the ``topics`` bridge: not the driver's)."""
        if snap.sample is None:
            return
        ns = self.stamp_ns(snap.k)
        _, x, f, pa, pb = snap.sample
        own = self._own_io
        if own:
            self.p_joint.msg.position[0] = x
            self.p_joint.publish_stamped(ns)
            self.p_force.msg.wrench.force.x = f
            self.p_force.publish_stamped(ns)
            self.p_pa.msg.fluid_pressure = pa
            self.p_pa.publish_stamped(ns)
            self.p_pb.msg.fluid_pressure = pb
            self.p_pb.publish_stamped(ns)
        self.p_cmd.publish(snap.command, ns)
        self.p_est.publish(snap.estimate, ns)
        if own:
            self.p_valve.publish((*snap.valve, pa - pb), ns)
        self.p_ref.msg.wrench.force.x = snap.force_reference
        self.p_ref.publish_stamped(ns)

    def publish_status(self) -> None:
        level = {"none": DiagnosticStatus.OK, "indicate": DiagnosticStatus.WARN}.get(self.action, DiagnosticStatus.ERROR)
        values = [KeyValue(key="action", value=self.action), KeyValue(key="trips", value=str(len(self.trips)))]
        values += [KeyValue(key=f"trip{i}", value=dumps(tr)) for i, tr in enumerate(self.trips)]
        last = self.trips[-1]["message"] if self.trips else "no trip"
        self.p_status.publish(DiagnosticStatus(level=level, name="realtime_controller: safety", hardware_id="rig",
                                               message=f"{self.action}: {last}", values=values))

    def publish_diagnostics(self) -> None:
        """The loop's counters, and its latency and jitter percentiles over the last second."""
        snap = self.snapshot
        if snap is None:
            return
        kv: dict[str, Any] = {**snap.counters, "period_s": self.period}
        if self._window:
            lat, late = np.asarray(self._window).T
            kv.update({"latency_p50_s": float(np.percentile(lat, 50)), "latency_p99_s": float(np.percentile(lat, 99)),
                       "jitter_p99_s": float(np.percentile(late, 99))})
        misses = snap.counters["deadline_misses"]
        status = DiagnosticStatus(
            level=DiagnosticStatus.OK if misses == 0 else DiagnosticStatus.WARN, name="realtime_controller: loop",
            hardware_id="rig", message=f"{snap.counters['ticks']} ticks, {misses} deadline misses, "
            f"{snap.counters['skipped_samples']} skipped samples",
            values=[KeyValue(key=k, value=f"{v:.6g}" if isinstance(v, float) else str(v)) for k, v in kv.items()])
        self.p_diag.publish(DiagnosticArray(status=[status]))

    def reset_latched(self) -> tuple[bool, str]:
        self._send(("reset",))
        return True, f"reset sent (was {self.action})"

    def _finish(self) -> None:
        if self.finished is None or self.finished.done():
            return
        res = self.result or {}
        rt = res.get("realtime", {})
        self.trips = res.get("trips", self.trips)
        self.action = res.get("safety_action", self.action)
        self.publish_status()
        self.publish_diagnostics()
        reason = rt.get("stop_reason")
        lat = rt.get("latency_p99_s")
        self.get_logger().info(
            f"run {'ended early: ' + reason if reason else 'complete'}: {rt.get('ticks', 0)} ticks, "
            f"{rt.get('deadline_misses', 0)} deadline misses, {rt.get('skipped_samples', 0)} skipped samples, "
            f"latency p99 {(lat or 0.0) * 1e6:.0f} us, safety action {self.action}"
            + (f", bag {res['bag']}" if res.get("bag") else ""))
        if res.get("bag_error"):
            self.get_logger().error(res["bag_error"])
        if self.part("node").exit_at_end or reason:
            self.finish_process(3 if reason or res.get("bag_error") else (5 if self.action in ("hold", "unload") else 0))

    def destroy_node(self) -> None:
        """Stopped before the end (a signal): the loop nulls the valve and writes its bag; the exit code says so."""
        if self.result is None and self.proc.is_alive():
            self._send(("stop",))
            if self.conn.poll(30.0):  # the loop's end, its bag included
                try:
                    while self.result is None and self.conn.poll(5.0):
                        kind, body = self.conn.recv()
                        if kind == "done":
                            self.result = body
                except (EOFError, OSError):
                    pass
            self.proc.join(timeout=5.0)
            if self.proc.is_alive():
                self.proc.terminate()
            self.exit_code = 3
            reason = (self.result or {}).get("realtime", {}).get("stop_reason") or "stopped"
            print(f"realtime_controller: the run ended early: {reason}", file=sys.stderr)
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    return run_nodes("realtime_controller", lambda: [RealtimeController()], args)


if __name__ == "__main__":
    raise SystemExit(main())
