"""position_controller: the inner position loop (adaptive backstepping or the classical law) -> servo-valve voltage."""

from __future__ import annotations

from typing import Any

from sensor_msgs.msg import FluidPressure, JointState

from ..contract import VALVE_NAMES, read, sample_index, stamp_ns
from ..core.control.position.observer import StateEstimate
from ..core.params import InnerParams, NominalParams
from ..core.stages import InnerStage
from ..ros.messages import NamedValuesPublisher
from ..ros.node import RigNode
from ..ros.sync import SampleSync
from ._main import run_nodes

INPUTS = ("pos", "pa", "pb", "est", "cmd")


class PositionControllerNode(RigNode):
    def __init__(self) -> None:
        super().__init__("position_controller", {"inner": ("inner.", InnerParams()),
                                                "nominal": ("nominal.", NominalParams())})
        self.stage = InnerStage(self.part("inner"), self.period, self.part("nominal"))
        self.invalid_inputs = 0
        self.stale_inputs: list[str] = []
        self.sync = SampleSync(tuple(INPUTS))
        self.p_valve = NamedValuesPublisher(self.pub(JointState, "/rig/valve_command"), VALVE_NAMES)
        self.sub(JointState, "/rig/joint_states", lambda m: self.put(m, "pos", m.position[0]))
        self.sub(FluidPressure, "/rig/pressure_a", lambda m: self.put(m, "pa", m.fluid_pressure))
        self.sub(FluidPressure, "/rig/pressure_b", lambda m: self.put(m, "pb", m.fluid_pressure))
        self.sub(JointState, "/rig/state_estimate", lambda m: self.put(m, "est", read(m, "/rig/state_estimate")))
        self.sub(JointState, "/rig/position_command", lambda m: self.put(m, "cmd", read(m, "/rig/position_command")))
        self.start_watchdog(list(INPUTS))

    def on_stale(self, names: list[str]) -> None:
        """Stale inputs: while any is stale, every new position sample is answered with valve null
        (if the position itself is stale nothing can be answered, and the valve driver, which
        nulls a stale command, takes over)."""
        self.stale_inputs = list(names)

    def put(self, msg: Any, key: str, value: Any) -> None:
        self.input_seen(key)
        k = sample_index(stamp_ns(msg), self.period)
        if k < self.sync.next_k:
            return
        if self.stale_inputs and key == "pos":
            self.invalid_inputs += 1
            self.p_valve.publish((0.0, 0.0, 0.0, value, 0.0, 0.0), self.stamp_ns(k))  # u = 0: U = 0 whatever P_L
            self.sync.drop_before(k + 1)
            return
        for j, slot in self.sync.put(k, key, value):
            self.step(j, slot)

    def step(self, k: int, s: dict[str, Any]) -> None:
        dt = self.period
        self.step_boundary(dt)
        cmd = s["cmd"]
        before = self.stage.invalid_inputs
        p_l = s["pa"] - s["pb"]
        feedforward = (cmd.velocity, cmd.acceleration, cmd.jerk)
        out = self.stage.step(dt, s["pos"], StateEstimate(*s["est"]), cmd.position, feedforward, cmd.valve_enable >= 0.5,
                              p_l)
        if self.stage.invalid_inputs != before:  # the stage's defined safe action: valve null, counted and logged
            self.invalid_inputs += 1
            self.get_logger().error(f"sample {k}: {self.stage.last_error}; valve null", throttle_duration_sec=1.0)
        self.p_valve.publish((out.voltage, out.flow_input, float(out.saturated), out.position_command,
                              out.velocity_command, p_l), self.stamp_ns(k))

    def apply_params(self, part: str, obj: Any) -> None:
        if part == "inner":
            self.stage.set_params(obj)
        elif part == "nominal":
            self.stage.set_nominal(obj)


def main(args: list[str] | None = None) -> int:
    return run_nodes("position_controller", lambda: [PositionControllerNode()], args)


if __name__ == "__main__":
    raise SystemExit(main())
