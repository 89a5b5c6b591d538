"""Approach protection for the paper's damping laws: approach to contact at limited speed.

Test machines approach a specimen at a limited speed and brake before the expected contact, so the
first contact is made slowly whatever the force loop would do. Eqs. (28)-(31) leave the approach to
the impedance: the fixed law's free-space speed is F_r / B_d (0.2 m/s in 4.1), the variable law's
F_r / B_i (1.1 m/s, the valve's top speed). This guard limits the raw position command's speed toward
the specimen (+x) and is not part of the law:

    out of contact:  v <= min(approach_speed, sqrt(contact_speed^2 + 2 a max(0, x_b - x_c)))
                     x_b = x_e_hat - approach_margin (the estimate may place the specimen too far)
    first loading:   v <= loading_speed until the measured force first reaches 98 % of the reference

After that it is inactive. Motion away from the specimen is never limited. When the guard limits the
command, the caller re-initialises the impedance state from the limited command (back-calculation), so
the law takes over from where the command is and the command never steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class ApproachLimits:
    """The guard's settings (``safety.approach_*``)."""

    speed: float  # m/s, free-space command speed toward the specimen
    contact_speed: float  # m/s, command speed at and after first contact until the load is reached
    deceleration: float  # m/s^2, braking toward x_e_hat - margin
    margin: float  # m, braking aims this far before the estimated contact position
    loading_speed: float = math.inf  # m/s, command speed in contact until the load is first reached


class ApproachGuard:
    """``limit(dt, command, contact_estimate, in_contact, force, force_reference)`` -> limited command."""

    def __init__(self, limits: ApproachLimits) -> None:
        self.limits = limits
        self.previous: float | None = None  # the last command given out
        self.done = False  # the load was reached once: the guard stays off

    def limit(self, dt: float, command: float, contact_estimate: float, in_contact: bool, force: float,
              force_reference: float) -> float:
        """The command after the speed limit (and remember it)."""
        prev = self.previous
        if prev is None or self.done:
            self.previous = command
            return command
        lim = self.limits
        if in_contact and force >= force_reference * 0.98:
            self.done = True  # the load is reached: the law is on its own from here
            self.previous = command
            return command
        if in_contact:
            v_max = lim.loading_speed
        else:
            room = max(0.0, contact_estimate - lim.margin - prev)
            v_max = min(lim.speed, math.sqrt(lim.contact_speed * lim.contact_speed + 2.0 * lim.deceleration * room))
        out = min(command, prev + v_max * dt)
        self.previous = out
        return out
