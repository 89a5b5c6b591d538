"""bench_simulator: the rig's physics behind the topics a hardware driver would publish.

Publishes the sensor samples stamped t_k = k T_s (then the ground truth and /clock), integrates
[t_k, t_k+1] with the valve command answering sample k. Pacing ``lockstep``: step k+1 only after
command k arrived (deterministic); ``realtime``: the plant on the wall clock (``bench_pacing.WallClockBench``),
a late command acts late and is not waited for; misses, skipped samples and latency go to /diagnostics.
"""

from __future__ import annotations

import math
import sys
import time
from typing import Any

from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.clock import Clock, ClockType
from sensor_msgs.msg import JointState

from ..contract import read, sample_index, stamp_ns
from ..core.params import FaultParams, PlantParams, SensorParams, ValveParams
from ..core.stages import BenchStage
from ..hardware.simulated import SimulatedHardware
from ..ros import inprocess
from ..ros.graph import contract_complete, controller_connected, foreign_report, missing_controllers
from ..ros.node import RigNode
from ..ros.qos import for_topic
from ..ros.spin import STOP
from ._main import run_nodes
from .bench_pacing import PacingStats, RealtimeTicks, RecorderFlow, WallClockBench, Watch, lockstep_watch
from .bench_params import SimulatorParams
from .bench_topics import BenchPublishers


class BenchSimulator(RigNode):
    def __init__(self) -> None:
        super().__init__("bench_simulator", {"plant": ("plant.", PlantParams()), "sensors": ("sensors.", SensorParams()),
                                             "valve": ("valve.", ValveParams()), "fault": ("fault.", FaultParams())},
                         SimulatorParams())
        self.stage = BenchStage(self.part("plant"), self.part("sensors"), self.part("valve"), self.part("fault"),
                                self.period)
        self.plant = self.stage.plant
        self.n_steps = self.part("run").steps
        self.held_voltage = 0.0
        self.stats = PacingStats()
        self.ticks = RealtimeTicks(self.period, self.part("node").stale_periods, self.stats)
        self.flow = RecorderFlow(self.part("node").recorder_window)
        self._resent_k, self._resends_k = -1, 0  # lockstep: the sample being resent and how often
        self._sent_at, self._t_first, self._run_wall = 0.0, time.monotonic(), float("nan")
        self._published_k = -1  # the last sample whose sensor messages went out
        self._finish_code: int | None = None  # set when the run has ended (its exit code)
        self.wall: WallClockBench | None = None  # realtime: the bench on the wall clock
        self._waiting_since = time.monotonic()
        self.started = False
        self.out = BenchPublishers(self)
        self.p_clock = self.out.clock  # contract_complete counts its readers
        # composed with the position controller the valve command comes in-process; the next step is an executor task
        self._valve_in: tuple[int, float] | None = None
        bus = inprocess.current()
        self._valve_local = bus is not None and bus.local("/rig/valve_command")
        self.sub(JointState, "/rig/valve_command", self.on_valve)
        self.sub(JointState, "/rig/recorder_status", self.on_recorder)
        self.create_subscription(DiagnosticStatus, "safety_status", self.on_safety, for_topic("/rig/safety_status"))
        self.create_subscription(DiagnosticStatus, "procedure_status", self.on_procedure,
                                 for_topic("/rig/procedure_status"))
        self.safety_action = "none"
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._start_t0 = time.monotonic()
        self._graph_ok_at: float | None = None
        self.t_start = self.create_timer(0.05, self.try_start, clock=steady)
        self.t_watch = None
        self.t_diag = self.create_timer(1.0, self.publish_diagnostics, clock=steady)
        self.t_foreign = self.create_timer(1.0, self.check_foreign, clock=steady)
        self._steady = steady
        self.get_logger().info(f"bench simulator: {self.part('run').scenario}, {self.n_steps} steps of "
                               f"{self.period * 1e3:g} ms, pacing {self.part('node').pacing}")

    # -- start ------------------------------------------------------------------------------
    def try_start(self) -> None:
        if self.started:
            return
        p = self.part("node")
        now = time.monotonic()
        waiting_recorder = p.recorder_window > 0 and not self.flow.ready  # recording: loss-free from sample 0
        complete = contract_complete(self, p.extra_subscribers) if p.start_on == "contract" else controller_connected(self)
        if p.wait_for_graph and (not complete or waiting_recorder):
            if now - self._start_t0 > p.graph_timeout:
                self.get_logger().error("the graph did not come up: a node of the contract is missing; stopping")
                self.finish_process(4)
            return
        if self._graph_ok_at is None:
            self._graph_ok_at = now
        # let endpoint matching settle: the graph's counts are discovery-level, and a writer can match its
        # readers later than they see it (Fast DDS with this profile: < 0.5 s); with observers (recorder,
        # collector) that must miss nothing from sample 0, wait 1 s
        settle = (1.0 if p.extra_subscribers else 0.3) if p.wait_for_graph else 0.0
        if now - self._graph_ok_at < settle:
            return
        vals = self.stage.peek_values()
        if not all(math.isfinite(v) for v in vals):
            self.get_logger().error(f"refusing to start: a feedback signal is invalid at t = 0 ({vals})")
            self.t_start.cancel()
            self.finish_process(5)
            return
        self.started = True
        self.t_start.cancel()
        self.get_logger().info("graph complete: starting")
        self._t_first = time.monotonic()
        if p.pacing == "realtime":
            self.wall = WallClockBench(SimulatedHardware.around(self.stage), self.n_steps, self.ticks, self.stats)
            self.t_watch = self.create_timer(self.period, self.realtime_tick, clock=self._steady)
        else:
            self.t_watch = self.create_timer(0.05, self.lockstep_watch, clock=self._steady)
        self.publish_sample()

    # -- stepping ---------------------------------------------------------------------------
    def publish_sample(self, due: int = 0) -> bool:
        """Publish sample k (realtime: the plant integrated up to sample ``due`` first); False if a dropout fault
        swallowed the sensor messages."""
        r = self.stage.sample() if self.wall is None else self.wall.read(due)
        y, g = r.sample, r.truth
        ns = self.stamp_ns(self.k)
        self._sent_at = time.monotonic()
        self._waiting_since = self._sent_at
        self.out.sample(ns, y, g, self.part("node").clock_publish_frequency)
        if y is not None:
            self._published_k = self.k
        return y is not None  # False: a sensor dropout, nothing on the sensor topics

    def on_safety(self, msg: DiagnosticStatus) -> None:
        values = {kv.key: kv.value for kv in msg.values}
        self.safety_action = values.get("action", "none")
        if self.safety_action == "stop" and self.started and self.k < self.n_steps:
            self.get_logger().error(f"safety stop: {msg.message}; valve null, the run ends")
            self.end_valve_null()

    def on_procedure(self, msg: DiagnosticStatus) -> None:
        """A test procedure that has ended ends the run after the sample it ended at (as offline)."""
        if any(kv.key == "state" and kv.value == "ended" for kv in msg.values) and self.started:
            self.n_steps = min(self.n_steps, self.k + 1)

    def advance(self, voltage: float) -> None:
        """Integrate one period with ``voltage`` held, then publish the next sample (or finish).

        While a dropout swallows the samples no command can answer them: the valve driver holds the
        last command and, once it is stale for ``stale_periods`` periods, applies valve null."""
        dropped = 0
        while True:
            self.step_boundary(self.period)
            if not math.isfinite(voltage):
                self.get_logger().error(f"non-finite valve command {voltage!r} at sample {self.k}: valve null")
            self.held_voltage = self.stage.advance(voltage)  # a non-finite command: valve null
            if self.k >= self.n_steps:
                self.finish()
                return
            if self.part("node").pacing == "lockstep" and self.flow.pause(self._published_k + 1):
                return  # flow control: resumed by on_recorder
            if self.publish_sample() or self.part("node").pacing == "realtime":
                return
            dropped += 1
            self.stats.stale_commands += 1
            if dropped >= self.part("node").stale_periods:
                voltage = 0.0

    def on_recorder(self, msg: JointState) -> None:
        # the first status (last_sample -1): every recorded topic is matched; a recorder names itself in frame_id
        self.flow.status(msg.header.frame_id, int(read(msg, "/rig/recorder_status").last_sample))
        if self.flow.resume(self._published_k + 1):
            self.publish_sample()

    def on_valve(self, msg: JointState) -> None:
        got = (sample_index(stamp_ns(msg), self.period), read(msg, "/rig/valve_command").voltage)
        ex = self.executor
        if self._valve_local and ex is not None and self.part("node").pacing == "lockstep":
            if STOP.is_set():  # SIGINT / SIGTERM: the executor would run the cascade of tasks to the end
                return
            self._valve_in = got  # taken now: the publisher reuses its message object
            ex.create_task(self._valve_task)  # the step that follows it: from the executor
        else:
            self.valve_at(*got)  # over DDS (already from the executor), or realtime: only kept for the next tick

    def _valve_task(self) -> None:
        got, self._valve_in = self._valve_in, None
        if got is not None:
            self.valve_at(*got)

    def valve_at(self, k: int, voltage: float) -> None:
        """The valve command ``voltage`` answering sample ``k``."""
        if not self.started or self.k >= self.n_steps or self._finish_code is not None:
            return
        if k == self.k:
            self.stats.latencies.append(time.monotonic() - self._sent_at)
        if self.wall is not None:  # realtime: the valve takes it now, whichever sample it answers
            self.wall.command(time.monotonic() - self._t_first, k, voltage)
        elif k == self.k:
            self.advance(voltage)

    def lockstep_watch(self) -> None:
        if self.k >= self.n_steps:
            return
        if self.flow.paused:
            self._waiting_since = time.monotonic()
            return
        waited = time.monotonic() - self._waiting_since
        if waited <= self.part("node").lockstep_timeout:
            return
        if self._resent_k != self.k:
            self._resent_k, self._resends_k = self.k, 0
        silent = missing_controllers(self)
        decision = lockstep_watch(waited, self.part("node").lockstep_timeout, self._resends_k, bool(silent))
        if decision == Watch.END:
            self.get_logger().error(f"no valve command for sample {self.k}: {', '.join(silent)} left the graph; "
                                    "valve null, ending the run")
            self.held_voltage = 0.0
            self.plant.step(self.period, 0.0)
            self.finish(code=6)
        elif decision == Watch.VALVE_NULL:
            self.stats.stale_commands += 1
            self.get_logger().error(f"no valve command for sample {self.k} after two resends: valve null",
                                    throttle_duration_sec=1.0)
            self.advance(0.0)
        elif decision == Watch.RESEND:
            self.stats.resends += 1
            self._resends_k += 1
            self.get_logger().warning(f"no valve command for sample {self.k} within the timeout: resending it")
            self.publish_sample()

    def check_foreign(self) -> None:
        """A second publisher on the rig's topics (another rig on this domain): valve null, the run ends (exit 7)."""
        report = foreign_report(self) if self._finish_code is None else None
        if report is not None:
            self.get_logger().error(report)
            if self.started:
                self.end_valve_null(7)
            else:
                self.t_start.cancel()
                self.finish_process(7)

    def end_valve_null(self, code: int = 0) -> None:
        """Valve null now, and the run ends."""
        self.held_voltage = 0.0
        if self.wall is not None:
            self.wall.null(time.monotonic() - self._t_first)
        self.finish(code)

    def realtime_tick(self) -> None:
        wall = self.wall
        if wall is None or self.k >= self.n_steps or self._finish_code is not None:
            return
        due = wall.due(time.monotonic() - self._t_first, self.k)
        if due is None:
            return
        self.step_boundary((due - self.k) * self.period)
        if due >= self.n_steps:
            wall.end()
            self.finish()
            return
        self.publish_sample(due)

    def finish(self, code: int = 0) -> None:
        if self.t_watch is not None:
            self.t_watch.cancel()
        self._finish_code = code
        self._run_wall = time.monotonic() - self._t_first
        self.publish_diagnostics()
        self.get_logger().info(self.stats.summary(self.k, self._run_wall))
        if self.part("node").exit_at_end:
            # a grace period lets in-flight answers to the last sample reach recorders before exit
            self._t_exit = self.create_timer(0.5, lambda: self.finish_process(self._finish_code), clock=self._steady)

    def destroy_node(self) -> None:
        """A run that started and was ended before its end (a signal): the exit code says so (3), not 0."""
        if self.started and self._finish_code is None and self.k < self.n_steps:
            self.exit_code = self.exit_code or 3
            print(f"bench_simulator: the run ended early at step {self.k} of {self.n_steps} "
                  f"({self.k * self.period:.4g} of {self.n_steps * self.period:.4g} s)", file=sys.stderr)
        super().destroy_node()

    def publish_diagnostics(self) -> None:
        s = self.stats
        self.out.diagnostics(s.misses == 0 and s.overruns == 0, f"{self.part('node').pacing}: step {self.k}/{self.n_steps}",
                             s.values(self.part("node").pacing, self.k, self.n_steps, self._run_wall),
                             self.stamp_ns(self.k))

    @property
    def k(self) -> int:
        """The sample the bench is at (BenchStage's)."""
        return self.stage.k

    def apply_params(self, part: str, obj: Any) -> None:
        self.stage.set_params(part, obj)


def main(args: list[str] | None = None) -> int:
    return run_nodes("bench_simulator", lambda: [BenchSimulator()], args)


if __name__ == "__main__":
    raise SystemExit(main())
