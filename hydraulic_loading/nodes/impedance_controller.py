"""impedance_controller: the outer loop (impedance, damping law, environment estimator, load spectrum)."""

from __future__ import annotations

from typing import Any

from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import JointState

from ..contract import COMMAND_NAMES, IMPEDANCE_NAMES, sample_index, stamp_ns
from ..core.outer import ImpedanceController
from ..core.params import EstimatorParams, OuterParams, SpectrumParams
from ..core.spectra import build_spectrum
from ..ros.messages import NamedValuesPublisher, StampedPublisher
from ..ros.node import RigNode
from ._main import run_nodes


class ImpedanceControllerNode(RigNode):
    def __init__(self) -> None:
        super().__init__("impedance_controller", {
            "outer": ("outer.", OuterParams()),
            "estimator": ("estimator.", EstimatorParams()),
            "spectrum": ("spectrum.", SpectrumParams()),
        })
        self.core = ImpedanceController(self.part("outer"), self.part("estimator"), build_spectrum(self.part("spectrum")))
        self.next_k = 0
        self._pos: dict[int, float] = {}
        self._force: dict[int, float] = {}
        self.p_cmd = NamedValuesPublisher(self.pub(JointState, "/rig/position_command"), COMMAND_NAMES)
        self.p_ref = StampedPublisher(self.pub(WrenchStamped, "/rig/force_reference"), WrenchStamped())
        self.p_state = NamedValuesPublisher(self.pub(JointState, "/rig/impedance_state"), IMPEDANCE_NAMES)
        self.sub(JointState, "/rig/joint_states", self.on_joint)
        self.sub(WrenchStamped, "/rig/load_cell", self.on_force)

    def on_joint(self, msg: JointState) -> None:
        self._pos[sample_index(stamp_ns(msg), self.period)] = msg.position[0]
        self.try_step()

    def on_force(self, msg: WrenchStamped) -> None:
        self._force[sample_index(stamp_ns(msg), self.period)] = msg.wrench.force.x
        self.try_step()

    def try_step(self) -> None:
        ready = sorted(k for k in self._pos if k in self._force and k >= self.next_k)
        for k in ready:
            self.step(k, self._pos.pop(k), self._force.pop(k))
        for buf in (self._pos, self._force):
            for k in [k for k in buf if k < self.next_k]:
                del buf[k]

    def step(self, k: int, position: float, force: float) -> None:
        dt = self.period
        self.step_boundary(dt)
        out = self.core.step(dt, k * dt, position, force)
        ns = self.stamp_ns(k)
        self.p_cmd.publish((out.position_command, *out.feedforward), ns)
        self.p_ref.msg.wrench.force.x = out.force_reference
        self.p_ref.publish_stamped(ns)
        self.p_state.publish((
            out.stiffness, out.contact_position, out.damping, out.force_error, out.force_error_rate,
            out.reference_position, float(out.in_contact),
        ), ns)
        self.next_k = k + 1

    def apply_params(self, part: str, obj: Any) -> None:
        if part == "outer":
            self.core.set_params(obj)
        elif part == "estimator":
            self.core.estimator.set_params(obj)
        elif part == "spectrum":
            self.core.spectrum = build_spectrum(obj)


def main(args: list[str] | None = None) -> int:
    return run_nodes("impedance_controller", lambda: [ImpedanceControllerNode()], args)


if __name__ == "__main__":
    raise SystemExit(main())
