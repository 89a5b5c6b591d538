"""Command filter (core.control.position.command): unit DC gain, consistent derivatives, bumpless bandwidth change, the lag
the derivative feed-forward removes."""

import itertools
import math

import pytest

from hydraulic_loading.core.control.position.command import CommandFilter

DT = 2e-4


def test_step_settles_with_continuous_derivatives():
    """A unit step of r: x_c settles at 1; the third derivative is continuous (its change per step is O(dt),
    bounded by w^4 dt; a discontinuous one would change by the same amount whatever the step)."""
    def worst_jump(dt):
        f = CommandFilter(600.0, 0.0)
        prev, worst = f.state, 0.0
        for _ in range(round(0.4 / dt)):
            s = f.step(dt, 1.0)
            worst, prev = max(worst, abs(s[3] - prev[3])), s
        return worst, prev

    j1, end = worst_jump(DT)
    j2, _ = worst_jump(DT / 2)
    assert end[0] == pytest.approx(1.0, abs=1e-9) and abs(end[1]) < 1e-6
    assert j1 <= 600.0**4 * DT
    assert 1.5 < j1 / j2 < 2.1  # O(dt): halving dt nearly halves it (1.77 at w dt = 0.12); a jump would give 1


def test_derivatives_are_the_derivatives_of_the_output():
    f = CommandFilter(300.0, 0.0)
    xs = [f.step(DT, 1.0) for _ in range(400)]
    for a, b in itertools.pairwise(xs[100:301]):
        assert (b[0] - a[0]) / DT == pytest.approx(0.5 * (a[1] + b[1]), rel=1e-3, abs=1e-6)


def test_feedforward_removes_the_filter_lag_on_a_ramp():
    """On a 1 m/s ramp the plain filter lags 4 / w; fed the ramp's derivative it does not."""
    plain, fed = CommandFilter(400.0, 0.0), CommandFilter(400.0, 0.0)
    for k in range(1, 3001):
        r = k * DT
        a = plain.step(DT, r)
        b = fed.step(DT, r, 1.0)
    assert r - a[0] == pytest.approx(4.0 / 400.0, rel=0.02)
    assert abs(r - b[0]) <= 1.0 * DT  # within one period of the ramp (the filter returns the state after the step)


def test_bandwidth_change_keeps_the_state():
    f = CommandFilter(600.0, 0.0)
    for _ in range(50):
        f.step(DT, 1.0)
    before = list(f.state)
    f.set_bandwidth(200.0)
    assert f.state == before
    assert not any(math.isnan(v) for v in f.step(DT, 1.0))
