"""rbf_observer: piston velocity and acceleration from the LVDT position and the applied valve input."""

from __future__ import annotations

import math
from typing import Any

from sensor_msgs.msg import JointState

from ..contract import ESTIMATE_NAMES, read, sample_index, stamp_ns
from ..core.params import NominalParams, ObserverParams
from ..core.stages import ObserverStage
from ..ros.messages import NamedValuesPublisher
from ..ros.node import RigNode
from ..ros.sync import SampleSync
from ._main import run_nodes


class RBFObserverNode(RigNode):
    """Sample k is estimated from x_p,k and U_{k-1} = f(u_{k-1}, P_L,k-1); in lockstep it waits for u_{k-1}.

    u_{k-1} and the P_L,k-1 it was computed with both come in the valve command, so the observer subscribes to no
    pressure topic (two deliveries a step fewer: bench/graph_hops.py)."""

    def __init__(self) -> None:
        super().__init__("rbf_observer", {"observer": ("observer.", ObserverParams()),
                                         "nominal": ("nominal.", NominalParams())})
        self.stage = ObserverStage(self.part("observer"), self.part("nominal"))
        # sample k needs x_p,k and, in lockstep, the command answering sample k - 1 (the input applied over the last
        # period: its u and the P_L it was computed with); in realtime it steps on x_p,k with the newest command
        self.lockstep = self.part("node").pacing == "lockstep"
        self.sync = SampleSync(("pos", "valve") if self.lockstep else ("pos",), held=("valve",))
        if self.lockstep:
            self.sync.put(0, "valve", (0.0, 0.0))  # sample 0: the valve at rest before the first command
        self.p_est = NamedValuesPublisher(self.pub(JointState, "/rig/state_estimate"), ESTIMATE_NAMES)
        self.sub(JointState, "/rig/joint_states", self.on_joint)
        self.sub(JointState, "/rig/valve_command", self.on_valve)
        self.start_watchdog(["joint_states"])

    def _k(self, msg: Any) -> int:
        return sample_index(stamp_ns(msg), self.period)

    def on_joint(self, msg: JointState) -> None:
        self.input_seen("joint_states")
        self._run(self.sync.put(self._k(msg), "pos", msg.position[0]))

    def on_valve(self, msg: JointState) -> None:
        v = read(msg, "/rig/valve_command")
        if self.lockstep:
            self._run(self.sync.put(self._k(msg) + 1, "valve", (v.voltage, v.load_pressure)))
        else:
            self.stage.applied(v.voltage, v.load_pressure)  # realtime: the newest command, as it comes

    def _run(self, ready: list[tuple[int, dict[str, Any]]]) -> None:
        for k, inputs in ready:
            if "valve" in inputs:
                self.stage.applied(*inputs["valve"])
            self.step(k, inputs["pos"])

    def step(self, k: int, position: float) -> None:
        dt = self.period
        self.step_boundary(dt)
        est = self.stage.step(dt, position)
        if not (math.isfinite(est.velocity) and math.isfinite(est.acceleration)):
            # the estimate diverged (e.g. realtime inputs out of step): restart it at the measurement
            self.get_logger().error(f"sample {k}: estimate diverged; observer restarted at x_p", throttle_duration_sec=1.0)
            self.stage = ObserverStage(self.part("observer"), self.part("nominal"))
            est = self.stage.step(dt, position)
        self.p_est.publish((est.position, est.velocity, est.acceleration), self.stamp_ns(k))

    def apply_params(self, part: str, obj: Any) -> None:
        if part == "observer":
            self.stage.observer.set_params(obj)
        elif part == "nominal":
            self.stage.observer.set_nominal(obj)


def main(args: list[str] | None = None) -> int:
    return run_nodes("rbf_observer", lambda: [RBFObserverNode()], args)


if __name__ == "__main__":
    raise SystemExit(main())
