"""All four rig nodes in one process on one executor (``hydraulic-loading run --composed``)."""

from __future__ import annotations

from ._main import run_nodes


def _nodes() -> list:
    from .bench_simulator import BenchSimulator
    from .impedance_controller import ImpedanceControllerNode
    from .position_controller import PositionControllerNode
    from .rbf_observer import RBFObserverNode

    return [ImpedanceControllerNode(), RBFObserverNode(), PositionControllerNode(), BenchSimulator()]


def main(args: list[str] | None = None) -> int:
    return run_nodes("composed", _nodes, args)


if __name__ == "__main__":
    raise SystemExit(main())
