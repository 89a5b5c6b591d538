"""What every position law shares: its output, its input error, and the valve's flow root.

A position law (``PositionLaw``) takes the position command and the state estimate and gives the valve
command; ``core.control.position.factory`` builds the one ``inner.law`` names.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

from ...params import InnerParams, NominalParams
from .observer import StateEstimate


class ControllerInputError(ValueError):
    """The position controller was given a non-finite input."""


@dataclass(slots=True)
class ValveCommand:
    """Output of one inner-loop step."""

    voltage: float  # u, V, within +-valve_input_limit
    flow_input: float  # U = u sqrt(P_s - sign(u) P_L) of the limited u
    saturated: bool
    position_command: float  # x_c after shaping, m
    velocity_command: float  # x_c', m/s


def project(value: float, low: float, high: float) -> float:
    """Discrete projection onto [low, high], eq. (10)."""
    return low if value < low else (high if value > high else value)


def load_flow_voltage(big_u: float, load_pressure: float, supply_pressure: float) -> float:
    """Invert U = u sqrt(P_s - sign(u) P_L) for u (sign(u) = sign(U)); root floored at 1 % of P_s."""
    arg = supply_pressure - load_pressure if big_u >= 0.0 else supply_pressure + load_pressure
    floor = 0.01 * supply_pressure
    return big_u / math.sqrt(arg if arg > floor else floor)


class PositionLaw(Protocol):
    """``step`` -> the valve command for one sample; ``set_params`` applies new gains at a step boundary."""

    params: InnerParams

    def set_params(self, params: InnerParams) -> None: ...

    def set_nominal(self, nominal: NominalParams) -> None: ...

    def step(self, dt: float, position: float, estimate: StateEstimate, raw_command: float, load_pressure: float,
             feedforward: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> ValveCommand: ...
