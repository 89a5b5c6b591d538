"""The hardware interface, shaped like ros2_control's ``hardware_interface::SystemInterface``.

Life cycle: ``configure(config)`` -> ``activate(t)`` -> { ``read(t)`` -> ``write(t, u)`` } every period ->
``deactivate(t)``. ``t`` is the controller's clock in seconds since activation (the wall clock in realtime,
k T_s in lockstep). ``read`` returns the newest sensor sample (or ``None`` when the hardware has none: a dropout,
handled as a missing sample by the supervisor); ``write`` sends the valve voltage, which the hardware holds until the
next write. ``deactivate`` puts the valve to its safe state (null). A failure in any of them raises
``HardwareError``: the controller treats it as a fault (valve null, the run stops with that reason).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

if TYPE_CHECKING:
    from ..core.bench.plant import GroundTruth, SensorSample
    from ..core.config import RigConfig


class HardwareError(RuntimeError):
    """The hardware failed to configure, read, write or deactivate; the message says what and why."""


@dataclass(slots=True)
class HardwareSample:
    """One read: the sensor sample (x_p m, F_1 N, P_A Pa, P_B Pa, its stamp in s) or ``None`` for a dropout; the
    ground truth where the hardware knows it (a simulation), else ``None``; and how many hardware periods the
    controller let pass since its previous read (1 when on time)."""

    sample: SensorSample | None
    truth: GroundTruth | None = None
    raw: SensorSample | None = None  # before injected faults (simulation), else the sample itself
    periods: int = 1


@runtime_checkable
class SystemInterface(Protocol):
    """What a driver implements (see docs/nodes.md, "A driver of one's own").

    A driver whose device is the timing master (a DAQ or EtherCAT master that samples on its own clock, a driver in
    another process) sets a class attribute ``paces_the_loop = True``: its ``read`` blocks until the next sample
    (at most two periods, then it reports a missing one), and the loop runs on those samples instead of its own
    deadlines, so the command answers each sample one compute time after it came."""

    def configure(self, config: RigConfig) -> None: ...

    def activate(self, t: float) -> None: ...

    def read(self, t: float) -> HardwareSample: ...

    def write(self, t: float, voltage: float) -> None: ...

    def deactivate(self, t: float) -> None: ...
