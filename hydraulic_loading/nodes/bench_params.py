"""The bench simulator node's own parameters (its pacing, start and flow control)."""

from __future__ import annotations

from dataclasses import dataclass

from ..contract import CLOCK_PUBLISH_FREQUENCY
from ..core.params import param
from ..ros.node import NodeParams


@dataclass(frozen=True)
class SimulatorParams(NodeParams):
    lockstep_timeout: float = param(1.0, "lockstep: resend the sample when no command came for this long", "s", 0.01, 60.0)
    wait_for_graph: bool = param(True, "wait until every contract topic has its publisher and subscribers")
    start_on: str = param("contract", "contract: the whole graph (wait_for_graph); controller: a controller on the "
                          "sensor and valve topics (a driver)", "", choices=("contract", "controller"))
    graph_timeout: float = param(30.0, "give up waiting for the graph after this long", "s", 0.1, 600.0)
    exit_at_end: bool = param(True, "exit when the run's duration is reached")
    extra_subscribers: int = param(0, "wait for this many more subscribers (recorders) on every series topic", "", 0, 16)
    stale_periods: int = param(20, "realtime: a valve command stale this many periods means valve null", "", 1, 10**6)
    recorder_window: int = param(
        0, "lockstep: pause while a recorder lags more than this many samples behind (0: no flow control)", "", 0, 10**9
    )
    clock_publish_frequency: float = param(
        CLOCK_PUBLISH_FREQUENCY, "publish /clock at this rate of sim time, at most once a step (0: every step)", "Hz",
        0.0, 1e6,
    )
