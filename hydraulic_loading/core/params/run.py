"""Parameters of a run: its length, control period and headline event."""

from __future__ import annotations

from dataclasses import dataclass

from ..schema import param


@dataclass(frozen=True)
class RunParams:
    """What a run is: its length, control period and damping law."""

    scenario: str = param("custom", "scenario name")
    duration: float = param(10.0, "simulated duration", "s", 1e-6, 1e6)
    control_period: float = param(2e-4, "T_s, control period (checked against the stability limit of the gains)", "s", 1e-5, 1e-2)
    headline_event: str = param(
        "approach", "which result is this case's table row", "",
        choices=("approach", "step", "stiffness_change", "sine"),
    )
    headline_time: float = param(0.0, "time of the headline event (programme time: from spectrum.start_time)", "s",
                                 0.0, 1e6)
    sine_start: float = param(5.0, "sine statistics are taken from this programme time on", "s", 0.0, 1e6)

    @property
    def steps(self) -> int:
        """Control periods in the run, round(duration / control_period)."""
        return int(round(self.duration / self.control_period))
