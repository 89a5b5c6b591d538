"""Bumpless parameter ramps (core.control.ramp)."""

import math
from dataclasses import dataclass

import pytest

from hydraulic_loading.core.control.ramp import ParameterRamp


@dataclass(frozen=True)
class P:
    gain: float = 1.0
    name: str = "a"
    limit: float = math.inf


def test_floats_move_linearly_and_others_switch_at_once():
    ramp = ParameterRamp(P(), P(gain=3.0, name="b"), 0.1)
    mid = ramp.step(0.05)
    assert mid.gain == pytest.approx(2.0) and mid.name == "b" and not ramp.done
    assert ramp.step(0.05) == P(gain=3.0, name="b") and ramp.done


def test_a_change_from_or_to_inf_switches_at_once():
    """(1 - a) inf + a 150 would stay inf (or give nan going back): a static valve model switches, not ramps."""
    ramp = ParameterRamp(P(), P(limit=150.0), 0.1)
    assert ramp.done and ramp.step(0.01).limit == 150.0
    back = ParameterRamp(P(limit=150.0), P(), 0.1)
    assert back.step(0.01).limit == math.inf


def test_zero_ramp_time_applies_at_once():
    assert ParameterRamp(P(), P(gain=2.0), 0.0).step(1e-4).gain == 2.0
