"""All four rig nodes in one process on one executor (``hydraulic-loading run --composed``), their messages
delivered in-process (``ros.inprocess``); DDS carries only what a subscriber outside the process takes."""

from __future__ import annotations

from ._main import run_nodes

NODES = ("impedance_controller", "rbf_observer", "position_controller", "bench_simulator")


def _nodes(bag_path: str | None = None) -> list:
    from .bench_simulator import BenchSimulator
    from .impedance_controller import ImpedanceControllerNode
    from .position_controller import PositionControllerNode
    from .rbf_observer import RBFObserverNode

    nodes = [ImpedanceControllerNode(), RBFObserverNode(), PositionControllerNode(), BenchSimulator()]
    if bag_path:
        from .bag_recorder import BagRecorder

        nodes.append(BagRecorder(bag_path, background_writer=True))  # the journal written on the other core
    return nodes


def main(args: list[str] | None = None) -> int:
    """``composed [--record-to BAG] --ros-args ...``: with ``--record-to`` the bag recorder runs in the process too
    and takes the rig's topics in-process (it encodes each message once, into the contract's fixed CDR layout)."""
    import sys

    from ..ros import inprocess

    argv = list(sys.argv if args is None else args)
    bag_path = None
    if "--record-to" in argv:
        i = argv.index("--record-to")
        bag_path = argv[i + 1]
        del argv[i:i + 2]
    bus = inprocess.activate(NODES)  # the four nodes hand their messages to each other directly
    built: list = []

    def build() -> list:
        built.extend(_nodes(bag_path))
        inprocess.route_clock(built, bus)  # and /clock to their time sources
        return built

    try:
        return run_nodes("composed", build, argv)
    finally:
        inprocess.deactivate()
        for node in built[len(NODES):]:  # the recorder: its journal becomes the rosbag2 directory
            node.close()


if __name__ == "__main__":
    raise SystemExit(main())
