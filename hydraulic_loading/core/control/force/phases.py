"""The test phases of the force loop, one explicit state machine (the laws are told which phase they are in).

    zero         the pre-test zero (t < spectrum.start_time): the actuator held where it is, the tare averaging
    approach     no contact yet (free space): the command moves towards the specimen
    contact      in contact, loading to the programme
    static_hold  in contact, the programme static and the force settled in its band for ``hold_time``
    unload       a safety unload ramps the force reference to zero
    held         a safety hold or stop, or an unload that has reached zero: the command frozen

A static hold is judged on the samples before the present one: ``settled_before`` and ``static_before`` are what
a law may act on at this sample (a step ends the hold at the sample after it), ``still`` is this sample's own
judgement. The programme is static while F_r is unchanged and, for a known programme, its derivatives are zero;
a reference streamed live, which has no derivatives, once it has been unchanged for ``hold_time``. Once settled,
only a force error twice the band ends the hold (a noise sample beyond the band does not).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum


class Phase(StrEnum):
    """A test phase (a str: its name in messages and JSON)."""

    ZERO = "zero"
    APPROACH = "approach"
    CONTACT = "contact"
    STATIC_HOLD = "static_hold"
    UNLOAD = "unload"
    HELD = "held"


@dataclass(slots=True)
class PhaseState:
    """The machine's state; the ``*_before`` flags are the judgement of the samples before this one."""

    phase: Phase = Phase.APPROACH
    static_before: bool = False  # the programme was static (judged up to the previous sample)
    settled_before: bool = False  # a static hold was in force at the previous sample
    still: bool = False  # this sample: programme unchanged, in contact, force within the band
    static: bool = False  # this sample's judgement of the programme
    static_time: float = 0.0  # s the reference has been unchanged
    settle_time: float = 0.0  # s the reference has been unchanged and the force in the band
    reference: float | None = None  # F_r at the previous sample


class PhaseMachine:
    """``judge(...)`` at every sample the law runs; ``enter(phase)`` where the shell overrides it (zero, held)."""

    def __init__(self, hold_time: float) -> None:
        self.hold_time = hold_time
        self.state = PhaseState()

    def enter(self, phase: Phase) -> PhaseState:
        """A phase the shell decides (the pre-test zero, a safety hold): the hold's timers are not advanced."""
        self.state.phase = phase
        return self.state

    def judge(self, dt: float, reference: tuple[float, float, float, float], in_contact: bool, force_error: float,
              band: float, unloading: bool, known: bool) -> PhaseState:
        """This sample's phase from F_r and its derivatives (``known``: from the programme), the contact, the
        force error F_E and the band it must settle in, and whether a safety unload is under way."""
        s = self.state
        f_r, f1, f2 = reference[0], reference[1], reference[2]
        s.static_before = s.static
        s.settled_before = s.settle_time >= self.hold_time
        unchanged = not unloading and f1 == 0.0 and f2 == 0.0 and f_r == s.reference
        s.static_time = s.static_time + dt if unchanged else 0.0
        s.still = unchanged and in_contact and abs(force_error) < (2.0 * band if s.settled_before else band)
        s.settle_time = s.settle_time + dt if s.still else 0.0
        s.static = unchanged and (known or s.static_time >= self.hold_time)
        s.reference = f_r
        if unloading:
            s.phase = Phase.UNLOAD
        elif not in_contact:
            s.phase = Phase.APPROACH
        else:
            s.phase = Phase.STATIC_HOLD if s.settle_time >= self.hold_time else Phase.CONTACT
        return s
