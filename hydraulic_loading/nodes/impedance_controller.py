"""impedance_controller: the outer loop (impedance, damping law, environment estimator, load spectrum)."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import FluidPressure, JointState
from std_srvs.srv import Trigger

from ..contract import COMMAND_NAMES, CYCLE_NAMES, IMPEDANCE_NAMES, read, sample_index, stamp_ns
from ..core.bench.plant import SensorSample
from ..core.control.procedure import ProcedureRunner, build_programme, status_fields
from ..core.control.procedure.checkpoint import restore
from ..core.params import EstimatorParams, OuterParams, SafetyParams, SpectrumParams, param
from ..core.stages import Feedback, OuterStage
from ..jsonio import dumps
from ..ros.messages import NamedValuesPublisher, StampedPublisher, stamp
from ..ros.node import NodeParams, RigNode
from ..ros.qos import for_topic
from ..ros.sync import SampleSync
from ..runs.checkpoint import CheckpointWriter, read_checkpoint
from ._main import run_nodes

SENSORS = ("joint_states", "load_cell", "pressure_a", "pressure_b")


@dataclass(frozen=True)
class ImpedanceNodeParams(NodeParams):
    checkpoint_path: str = param("", "a procedure's checkpoint file, written at every change and every second ('': "
                                 "none; docs/procedures.md)")
    resume_from: str = param("", "continue the procedure from this checkpoint file at start ('': from its start)")


class ImpedanceControllerNode(RigNode):
    def __init__(self) -> None:
        super().__init__("impedance_controller", {
            "outer": ("outer.", OuterParams()),
            "estimator": ("estimator.", EstimatorParams()),
            "spectrum": ("spectrum.", SpectrumParams()),
            "safety": ("safety.", SafetyParams()),
        }, ImpedanceNodeParams())
        programme = build_programme(self.part("spectrum"))
        node = self.part("node")
        if node.resume_from and isinstance(programme, ProcedureRunner):
            restore(programme, read_checkpoint(Path(node.resume_from)))
        self.stage = OuterStage(self.part("outer"), self.part("estimator"), programme, self.part("safety"))
        self.checkpoint = CheckpointWriter(Path(node.checkpoint_path), programme, self.stage.law.tare) \
            if node.checkpoint_path and isinstance(programme, ProcedureRunner) else None
        self.supervisor = self.stage.supervisor
        self.core = self.stage.law
        self._latest: dict[str, Any] = {"velocity": 0.0, "saturated": False, "voltage": 0.0}
        self._n_trips = 0
        self.p_status = self.create_publisher(DiagnosticStatus, "safety_status", for_topic("/rig/safety_status"))
        self.p_procedure = self.create_publisher(DiagnosticStatus, "procedure_status",
                                                 for_topic("/rig/procedure_status"))
        self._n_procedure = 0  # entries of the procedure's status log published
        self.p_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.create_service(Trigger, "~/reset", self.on_reset)
        self.sub(JointState, "/rig/state_estimate", lambda m: self._set("velocity", read(m, "/rig/state_estimate").velocity))
        self.sub(JointState, "/rig/valve_command", self.on_valve)
        self.next_k = 0
        # sample k's four sensors: the step waits for all of them (the supervisor checks the pressures of the
        # sample it steps on, as offline; the simulator sends the pressures first, so this costs no wait)
        self.sync = SampleSync(SENSORS)
        self.sub(FluidPressure, "/rig/pressure_a", lambda m: self.on_input("pressure_a", m, m.fluid_pressure))
        self.sub(FluidPressure, "/rig/pressure_b", lambda m: self.on_input("pressure_b", m, m.fluid_pressure))
        self.p_cmd = NamedValuesPublisher(self.pub(JointState, "/rig/position_command"), COMMAND_NAMES)
        self.p_ref = StampedPublisher(self.pub(WrenchStamped, "/rig/force_reference"), WrenchStamped())
        self.p_state = NamedValuesPublisher(self.pub(JointState, "/rig/impedance_state"), IMPEDANCE_NAMES)
        self.p_cycles = NamedValuesPublisher(self.pub(JointState, "/rig/cycle_records"), CYCLE_NAMES)
        self._n_cycles = 0  # entries of the procedure's cycle log published
        self.sub(JointState, "/rig/joint_states", lambda m: self.on_input("joint_states", m, m.position[0]))
        self.sub(WrenchStamped, "/rig/load_cell", lambda m: self.on_input("load_cell", m, m.wrench.force.x))
        self.start_watchdog(["joint_states", "load_cell", "pressure_a", "pressure_b"])

    def on_stale(self, names: list[str]) -> None:
        """Stale sensor inputs: the outer loop holds its command (a latched trip, cleared by reset)."""
        if names:
            t = self.next_k * self.period
            self.supervisor.trip(t, "stale " + "/".join(names), 0.0, 0.0, "hold", self.supervisor.cycles_at(t),
                                 f"no {', '.join(names)} for the watchdog time")
            self.core.set_action(self.supervisor.action, t, self.part("safety").unload_rate)
            self.publish_status(self.stamp_ns(self.next_k))

    def on_input(self, name: str, msg: Any, value: float) -> None:
        self.input_seen(name)
        for k, s in self.sync.put(sample_index(stamp_ns(msg), self.period), name, value):
            self.step(k, (s["joint_states"], s["load_cell"], s["pressure_a"], s["pressure_b"]))

    def _cross_check(self, values: dict[str, Any]) -> None:
        super()._cross_check(values)
        stage = getattr(self, "stage", None)  # None while the node is being built
        programme = None if stage is None else stage.law.spectrum
        if (self._started and "spectrum" in values and values["spectrum"] != self.params.values["spectrum"]
                and isinstance(programme, ProcedureRunner) and not programme.finished):
            from ..core.params import ParameterError

            raise ParameterError("spectrum.kind", f"procedure {programme.procedure.name!r} is running (step "
                                 f"{programme.index + 1}): its programme cannot change under it (hold it with "
                                 "`hydraulic-loading procedure hold`, or end the run and start the new one)")
        if self._started and "outer" in values:
            from ..core.validation.stability import check_damping

            check_damping(values["outer"], self.core.estimator.stiffness)  # against the current estimate

    def _set(self, key: str, value: Any) -> None:
        self._latest[key] = value

    def on_valve(self, msg: JointState) -> None:
        v = read(msg, "/rig/valve_command")
        self._latest["saturated"], self._latest["voltage"] = v.saturated > 0.5, v.voltage

    def step(self, k: int, sample: tuple[float, float, float, float]) -> None:
        """Sample k = (x_p, F_1, P_A, P_B) with the previous sample's estimate and valve state."""
        dt = self.period
        lat = self._latest
        if k > self.next_k and self.part("node").pacing == "lockstep":
            # samples the bench never published (a sensor dropout): missing samples for the supervisor, as offline
            for j in range(self.next_k, k):
                self.step_boundary(dt)
                self.stage.step(dt, j * dt, None, Feedback(lat["velocity"], lat["saturated"], lat["voltage"]))
        self.step_boundary(dt)
        y = SensorSample(k * dt, *sample)
        result = self.stage.step(dt, k * dt, y, Feedback(lat["velocity"], lat["saturated"], lat["voltage"]))
        out, run = result.output, result.run
        ns = self.stamp_ns(k)
        self.p_cmd.publish((out.position_command, *out.feedforward, 1.0 if run else 0.0), ns)
        self.p_ref.msg.wrench.force.x = out.force_reference
        self.p_ref.publish_stamped(ns)
        self.p_state.publish((
            out.stiffness, out.contact_position, out.damping, out.force_error, out.force_error_rate,
            out.reference_position, float(out.in_contact),
        ), ns)
        if len(self.supervisor.trips) != self._n_trips or k == 0:
            self.publish_status(ns)
        programme = self.stage.law.spectrum
        if isinstance(programme, ProcedureRunner) and len(programme.status_log) > self._n_procedure:
            for _, status in programme.status_log[self._n_procedure:]:
                level, message, values = status_fields(status)
                self.p_procedure.publish(DiagnosticStatus(level=level, name="impedance_controller: procedure",
                                                          hardware_id="rig", message=message,
                                                          values=[KeyValue(key=a, value=b) for a, b in values]))
            self._n_procedure = len(programme.status_log)
        if isinstance(programme, ProcedureRunner) and len(programme.cycle_log) > self._n_cycles:
            for t, *values in programme.cycle_log[self._n_cycles:]:
                self.p_cycles.publish(tuple(values), self.stamp_ns(round(t / dt)))
            self._n_cycles = len(programme.cycle_log)
        if self.checkpoint is not None:
            self.checkpoint.update(k * dt)
        self.next_k = k + 1

    def publish_status(self, ns: int) -> None:
        """Latched /rig/safety_status and each new trip on /diagnostics."""
        sup = self.supervisor
        new = sup.trips[self._n_trips:]
        self._n_trips = len(sup.trips)
        level = {"none": DiagnosticStatus.OK, "indicate": DiagnosticStatus.WARN}.get(sup.action, DiagnosticStatus.ERROR)
        values = [KeyValue(key="action", value=sup.action), KeyValue(key="trips", value=str(len(sup.trips))),
                  KeyValue(key="invalid_samples", value=str(sup.invalid_samples))]
        for i, tr in enumerate(sup.trips):
            values.append(KeyValue(key=f"trip{i}", value=dumps(asdict(tr))))
        last = sup.trips[-1].message if sup.trips else "no trip"
        status = DiagnosticStatus(level=level, name="impedance_controller: safety", hardware_id="rig",
                                  message=f"{sup.action}: {last}", values=values)
        self.p_status.publish(status)
        if new:
            arr = DiagnosticArray(status=[DiagnosticStatus(
                level=DiagnosticStatus.WARN if tr.action == "indicate" else DiagnosticStatus.ERROR,
                name=f"safety: {tr.source}", hardware_id="rig", message=tr.message,
                values=[KeyValue(key=k, value=str(v)) for k, v in asdict(tr).items()]) for tr in new])
            arr.header.stamp = stamp(ns)
            self.p_diag.publish(arr)
        for tr in new:  # one call site per severity (rclpy refuses to change it between calls)
            text = f"safety trip: {tr.message} -> {tr.action} (t = {tr.time:.4f} s, cycle {tr.cycles:g})"
            if tr.action == "indicate":
                self.get_logger().warning(text)
            else:
                self.get_logger().error(text)

    def reset_latched(self) -> tuple[bool, str]:
        was = self.supervisor.action
        self.supervisor.reset()
        self.core.set_action("none", self.next_k * self.period, self.part("safety").unload_rate)
        self.publish_status(self.stamp_ns(self.next_k))
        return True, f"reset (was {was})"

    def procedure_request(self, what: str) -> tuple[bool, str]:
        programme = self.stage.law.spectrum
        if not isinstance(programme, ProcedureRunner):
            return False, "the programme is no procedure (spectrum.kind is not procedure)"
        try:
            return True, programme.request(what)
        except ValueError as exc:
            return False, str(exc)

    def apply_params(self, part: str, obj: Any) -> None:
        self.stage.set_params(part, obj)
        if part == "spectrum":
            self._n_procedure = self._n_cycles = 0  # a new programme: its logs start again


def main(args: list[str] | None = None) -> int:
    return run_nodes("impedance_controller", lambda: [ImpedanceControllerNode()], args)


if __name__ == "__main__":
    raise SystemExit(main())
