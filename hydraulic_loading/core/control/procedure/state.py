"""The procedure's states and what it judges at each sample."""

from __future__ import annotations

from dataclasses import dataclass


class State:
    WAITING = "waiting"  # before the programme (a pre-test zero)
    RUNNING = "running"
    HELD = "held"  # the procedure's hold (or after its unload): F_r fixed, the clock paused
    UNLOADING = "unloading"  # the procedure's unload: F_r ramps to 0
    RETURNING = "returning"  # back to the programme after a hold or unload
    INTERLOCK = "interlock"  # the supervisor's hold / unload / stop is in force
    ENDED = "ended"


@dataclass(slots=True)
class ProcedureSignals:
    """What the procedure judges at one sample: measured (tared) F_1 [N], x_p [m], K_m_hat [N/m], contact, the
    load cell's noise [N], the supervisor's action and the F_r the law used, and a specimen failure if one tripped."""

    time: float
    force: float
    position: float
    stiffness: float
    in_contact: bool
    force_noise: float
    action: str
    force_reference: float
    failure: str | None = None
    noise_measured: bool = True  # the tare has measured the load cell's noise (it has frozen at contact)
