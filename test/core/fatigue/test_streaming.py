"""Streaming rainflow: at every length of the stream it counts what the rainflow library counts over the whole."""

from __future__ import annotations

import numpy as np
import pytest

from hydraulic_loading.core.fatigue import BasquinCurve, StreamingRainflow, cycle_count, miner_damage, rainflow_cycles

ASTM_E1049 = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0]


def _turning_points(rng: np.random.Generator, n: int) -> list[float]:
    x = np.cumsum(rng.normal(size=n))
    d = np.sign(np.diff(x))
    keep = [0] + [i for i in range(1, len(x) - 1) if d[i - 1] != d[i]] + [len(x) - 1]
    return (100.0 * x[keep]).tolist()


def test_the_astm_example_streamed_point_by_point():
    s = StreamingRainflow(BasquinCurve(50.0, -0.2), batch=1)
    for v in ASTM_E1049:
        s.add(v)
    assert s.cycles == pytest.approx(4.0)
    assert s.damage == pytest.approx(miner_damage(rainflow_cycles(ASTM_E1049), BasquinCurve(50.0, -0.2)), rel=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_counts_and_damage_equal_the_whole_history_at_every_batch_size(seed):
    rng = np.random.default_rng(seed)
    curve = BasquinCurve(500.0, -0.2)
    for _ in range(50):
        points = _turning_points(rng, int(rng.integers(3, 600)))
        s = StreamingRainflow(curve, batch=int(rng.integers(1, 64)))
        cut = int(rng.integers(1, len(points)))  # and in the middle of the stream, too
        for v in points[:cut]:
            s.add(v)
        whole = rainflow_cycles(points[:cut])
        assert s.cycles == pytest.approx(cycle_count(whole), abs=1e-9)
        assert s.damage == pytest.approx(miner_damage(whole, curve), rel=1e-9, abs=1e-300)
        for v in points[cut:]:
            s.add(v)
        whole = rainflow_cycles(points)
        assert s.cycles == pytest.approx(cycle_count(whole), abs=1e-9)
        assert s.damage == pytest.approx(miner_damage(whole, curve), rel=1e-9, abs=1e-300)


def test_the_residue_stays_small_on_a_long_constant_amplitude_stream():
    s = StreamingRainflow(None)
    for i in range(20_000):
        s.add(100.0 if i % 2 else -100.0)
    assert len(s.residue) <= 3 and s.cycles == pytest.approx(9_999.5)
    assert s.damage == 0.0  # no S-N curve


def test_ties_of_equal_ranges_count_as_the_library_counts_them():
    rng = np.random.default_rng(7)
    curve = BasquinCurve(50.0, -0.2)
    for _ in range(300):
        points: list[float] = []
        for v in rng.integers(-4, 5, size=int(rng.integers(3, 200))).astype(float).tolist():
            if points and v == points[-1]:
                continue
            if len(points) >= 2 and (points[-1] - points[-2]) * (v - points[-1]) > 0:
                points[-1] = v  # still rising (falling): the same turning point
            else:
                points.append(v)
        s = StreamingRainflow(curve, batch=int(rng.integers(1, 20)))
        for v in points:
            s.add(v)
        whole = rainflow_cycles(points)
        assert s.cycles == pytest.approx(cycle_count(whole), abs=1e-9)
        assert s.damage == pytest.approx(miner_damage(whole, curve), rel=1e-9)
