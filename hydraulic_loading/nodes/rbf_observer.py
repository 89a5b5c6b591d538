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
from ._main import run_nodes


class RBFObserverNode(RigNode):
    """Sample k is estimated from x_p,k and U_{k-1} = f(u_{k-1}, P_L,k-1); in lockstep it waits for u_{k-1}.

    u_{k-1} and the P_L,k-1 it was computed with both come in the valve command, so the observer subscribes to no
    pressure topic (two deliveries a step fewer: bench/graph_hops.py)."""

    def __init__(self) -> None:
        super().__init__("rbf_observer", {"observer": ("observer.", ObserverParams()),
                                         "nominal": ("nominal.", NominalParams())})
        self.stage = ObserverStage(self.part("observer"), self.part("nominal"))
        self.next_k = 0
        self.applied_k = -1  # index of the last valve command whose input U is known
        self._pos: dict[int, float] = {}
        self._valve: dict[int, tuple[float, float]] = {}  # k -> (u_k, P_L,k)
        self.p_est = NamedValuesPublisher(self.pub(JointState, "/rig/state_estimate"), ESTIMATE_NAMES)
        self.sub(JointState, "/rig/joint_states", self.on_joint)
        self.sub(JointState, "/rig/valve_command", self.on_valve)
        self.start_watchdog(["joint_states"])

    def _k(self, msg: Any) -> int:
        return sample_index(stamp_ns(msg), self.period)

    def on_joint(self, msg: JointState) -> None:
        self.input_seen("joint_states")
        self._pos[self._k(msg)] = msg.position[0]
        self.advance()

    def on_valve(self, msg: JointState) -> None:
        v = read(msg, "/rig/valve_command")
        self._valve[self._k(msg)] = (v.voltage, v.load_pressure)
        self.advance()

    def advance(self) -> None:
        lockstep = self.part("node").pacing == "lockstep"
        while True:
            # take in the valve commands, in order
            nxt = self.applied_k + 1
            if nxt in self._valve:
                self.stage.applied(*self._valve.pop(nxt))
                self.applied_k = nxt
                continue
            k = self.next_k
            if k in self._pos and (self.applied_k >= k - 1 or not lockstep):
                self.step(k, self._pos.pop(k))
                continue
            if not lockstep and self._pos:
                newest = max(self._pos)
                if newest > k:  # realtime: skip what we fell behind on
                    self.next_k = newest
                    continue
            break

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
        self.next_k = k + 1

    def apply_params(self, part: str, obj: Any) -> None:
        if part == "observer":
            self.stage.observer.set_params(obj)
        elif part == "nominal":
            self.stage.observer.set_nominal(obj)


def main(args: list[str] | None = None) -> int:
    return run_nodes("rbf_observer", lambda: [RBFObserverNode()], args)


if __name__ == "__main__":
    raise SystemExit(main())
