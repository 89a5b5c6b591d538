"""Parameters of the specimen protection: the limit table, its actions and the protections."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

from ..schema import param


class SafetyAction(StrEnum):
    """The supervisor's actions in rising severity (a str: equal to its name in parameters and JSON)."""

    NONE = "none"
    INDICATE = "indicate"
    HOLD = "hold"  # hold the current position command
    UNLOAD = "unload"  # ramp the force reference to zero at unload_rate, then hold
    STOP = "stop"  # valve to null, controllers frozen, the run ends


ACTIONS = tuple(a.value for a in SafetyAction)


SEVERITY = {a: i for i, a in enumerate(ACTIONS)}


ACTION_CHOICES = ACTIONS[1:]


@dataclass(frozen=True)
class SafetyParams:
    """The limit table and the protections (ROS parameters ``safety.*``)."""

    contact_force_low: float = param(-50.0, "contact force lower limit (a pull on the specimen)", "N", -1e7, 1e7)
    contact_force_high: float = param(3000.0, "contact force upper limit", "N", -1e7, 1e7)
    contact_force_action: str = param("unload", "action on a contact-force limit", choices=ACTION_CHOICES)
    position_low: float = param(-0.05, "piston position lower limit (stroke end)", "m", -1.0, 1.0)
    position_high: float = param(0.30, "piston position upper limit (stroke end)", "m", -1.0, 1.0)
    position_action: str = param("stop", "action on a stroke-end limit", choices=ACTION_CHOICES)
    velocity_limit: float = param(1.5, "|piston velocity| limit (estimate)", "m/s", 0.0, 100.0)
    velocity_action: str = param("hold", "action on the velocity limit", choices=ACTION_CHOICES)
    pressure_low: float = param(-1e5, "chamber pressure lower limit (cavitation)", "Pa", -1e7, 1e8)
    pressure_high: float = param(10.5e6, "chamber pressure upper limit", "Pa", -1e7, 1e8)
    pressure_action: str = param("indicate", "action on a chamber-pressure limit", choices=ACTION_CHOICES)
    force_error_limit: float = param(200.0, "|F_r - F_1| limit, checked once the force first reached its reference",
                                     "N", 0.0, 1e7)
    force_error_action: str = param("hold", "action on the tracking-error limit", choices=ACTION_CHOICES)
    saturation_time_limit: float = param(0.5, "longest time the valve may stay saturated", "s", 0.0, 1e3)
    saturation_action: str = param("hold", "action on valve saturation", choices=ACTION_CHOICES)
    contact_overshoot_pct: float = param(2.0, "approach protection: peak contact force above the reference, % of it",
                                         "%", 0.0, 1e3)
    contact_overshoot_action: str = param("indicate", "action when the approach overshoots", choices=ACTION_CHOICES)
    approach_protection: bool = param(
        True, "approach to contact at limited speed for the paper's laws (fixed, variable)")
    operator_lock: bool = param(True, "safety.* changes and reset only from the operator channel (the rig's user, "
                                "its machine)")
    approach_speed: float = param(0.3, "approach protection: free-space speed limit of the command toward the "
                                  "specimen", "m/s", 1e-4, 10.0)
    approach_contact_speed: float = param(0.05, "approach protection: the command reaches the braking point "
                                          "(x_e_hat - approach_margin) at this speed", "m/s", 1e-5, 10.0)
    approach_deceleration: float = param(5.0, "approach protection: braking toward the braking point", "m/s^2",
                                         1e-3, 1e5)
    approach_margin: float = param(
        0.01, "approach protection: braking aims this far before the estimated contact position", "m", 0.0, 1.0)
    approach_loading_speed: float = param(0.2, "approach protection: command speed in contact until the load "
                                          "first reaches 98 % of the reference (inf: no limit)", "m/s", 1e-5, math.inf)
    validity_action: str = param("stop", "action on an invalid (NaN, inf, out-of-range) sample", choices=ACTION_CHOICES)
    max_force_rate: float = param(2e5, "plausibility: the load cell cannot change faster than this (SEA + valve: "
                                  "~3e4 N/s)", "N/s", 1.0, 1e12)
    stuck_samples: int = param(25, "a load-cell reading identical for this many samples ...", "", 2, 10**6)
    stuck_motion: float = param(2e-5, "... while the piston moved more than this is a stuck sensor", "m", 0.0, 1.0)
    implausible_action: str = param("indicate", "action on an implausible (rejected) load-cell sample",
                                    choices=ACTION_CHOICES)
    stale_periods: int = param(20, "an input missing for this many periods trips the watchdog", "", 1, 10**6)
    watchdog_action: str = param("stop", "action when an input is stale", choices=ACTION_CHOICES)
    unload_rate: float = param(5000.0, "unload: the force reference ramps to zero this fast", "N/s", 1.0, 1e9)
    stiffness_drop_pct: float = param(10.0, "specimen health: stiffness drop (vs. its value after contact) that trips",
                                      "%", 0.1, 100.0)
    fracture_drop_pct: float = param(50.0, "specimen health: sudden loss of this much of the load is a fracture",
                                     "%", 1.0, 100.0)
    health_settle_time: float = param(0.3, "the stiffness reference is taken this long after first contact", "s",
                                      0.0, 1e3)
    health_action: str = param("hold", "action on a stiffness drop or fracture (hold: position hold where the piston "
                               "is)", choices=ACTION_CHOICES)
    health_confirm_time: float = param(0.02, "a stiffness drop must last this long to trip", "s", 0.0, 1e3)
    force_error_delay: float = param(0.5, "the tracking-error limit is checked only this long after a jump of F_r",
                                     "s", 0.0, 1e3)
    chatter_limit: float = param(3.0, "valve chatter (a limit cycle): RMS of the valve command's step-to-step change "
                                 "above this", "V", 1e-3, 20.0)
    chatter_window: float = param(0.05, "valve chatter: the RMS is taken over this long", "s", 1e-3, 10.0)
    chatter_action: str = param("stop", "action on valve chatter (valve null: the position loop is unstable)",
                                choices=ACTION_CHOICES)
    enforce: bool = param(True, "apply the actions (false: every trip only indicates, e.g. to run the paper's laws as "
                          "published)")
