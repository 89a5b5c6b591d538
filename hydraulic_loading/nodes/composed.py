"""All four rig nodes in one process on one executor (``hydraulic-loading run --composed``), their messages
delivered in-process (``ros.inprocess``); DDS carries only what a subscriber outside the process takes."""

from __future__ import annotations

from ._main import run_nodes

NODES = ("impedance_controller", "rbf_observer", "position_controller", "bench_simulator")


def _nodes() -> list:
    from .bench_simulator import BenchSimulator
    from .impedance_controller import ImpedanceControllerNode
    from .position_controller import PositionControllerNode
    from .rbf_observer import RBFObserverNode

    return [ImpedanceControllerNode(), RBFObserverNode(), PositionControllerNode(), BenchSimulator()]


def main(args: list[str] | None = None) -> int:
    from ..ros import inprocess

    bus = inprocess.activate(NODES)  # the four nodes hand their messages to each other directly

    def build() -> list:
        nodes = _nodes()
        inprocess.route_clock(nodes, bus)  # and /clock to their time sources
        return nodes

    try:
        return run_nodes("composed", build, args)
    finally:
        inprocess.deactivate()


if __name__ == "__main__":
    raise SystemExit(main())
