"""Fatigue primitives shared by the test procedures (core.control.procedure) and the analysis
(core.analysis.fatigue): reversals of the measured force, rainflow cycles, streaming rainflow damage, Basquin–Miner."""

from .counting import BasquinCurve, Cycle, cycle_count, miner_damage, rainflow_cycles
from .reversals import Reversal, ReversalDetector, detect_reversals
from .streaming import StreamingRainflow

__all__ = ["BasquinCurve", "Cycle", "Reversal", "ReversalDetector", "StreamingRainflow", "cycle_count",
           "detect_reversals", "miner_damage", "rainflow_cycles"]
