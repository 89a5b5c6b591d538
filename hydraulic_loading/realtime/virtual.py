"""A virtual wall clock for the realtime loop: deterministic lateness, for the fault matrix and the tests.

``VirtualClock`` moves only when slept on or when a read costs time; ``LateHardware`` is the simulated bench whose
k-th read takes ``cost(k)`` seconds of that clock (a stalled or overloaded controller), so a late command acts
late on the plant exactly as it would on the wall clock.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ..hardware.interface import HardwareSample
from ..hardware.simulated import SimulatedHardware


class VirtualClock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.now += seconds


class LateHardware(SimulatedHardware):
    def __init__(self, clock: VirtualClock, cost: Callable[[int], float]) -> None:
        super().__init__()
        self.clock, self.cost, self.reads = clock, cost, 0

    def read(self, t: float) -> HardwareSample:
        hs = super().read(t)
        self.clock.now += self.cost(self.reads)
        self.reads += 1
        return hs


def late_loop_kwargs(cost: Callable[[int], float]) -> dict[str, Any]:
    """``run_realtime`` keyword arguments for a run on the virtual clock with reads that cost ``cost(k)``."""
    from .loop import LoopParams

    clock = VirtualClock()
    return {"hardware": LateHardware(clock, cost), "clock": clock, "sleep": clock.sleep,
            "loop_params": LoopParams(spin_margin=0.0)}
