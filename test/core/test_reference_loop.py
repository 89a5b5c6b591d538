"""bench/reference_loop.py is the core's control step written over local floats (issue 15): it must stay the
same step, or the offline-speed ratio it gives means nothing. It also pins the core's arithmetic: a change to
a stage that the reference does not mirror shows up here."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from hydraulic_loading.core.loop import RigLoop
from hydraulic_loading.scenarios import load_scenario

_PATH = Path(__file__).resolve().parents[2] / "bench" / "reference_loop.py"
_spec = importlib.util.spec_from_file_location("reference_loop", _PATH)
reference_loop = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(reference_loop)


@pytest.mark.parametrize("case", ["constant_force", "step_spectrum", "stiffness_change", "sine"])
def test_reference_loop_gives_the_core_forces(case: str) -> None:
    # 0.6 s: free space, the first contact, the RLS identification and (sine) the load cycles; stiffness_change has
    # its jump moved into that window (the RLS change detection and covariance reset run too)
    extra = {"plant.stiffness_step_time": 0.4} if case == "stiffness_change" else {}
    cfg, _ = load_scenario(case, {"duration": 0.6, **extra})
    ref, _ = reference_loop.reference_run(cfg)
    loop = RigLoop(cfg)
    core = [loop.step().truth.force for _ in range(cfg.run.steps)]
    assert max(core) > 100.0  # the run loaded the specimen
    assert max(abs(a - b) for a, b in zip(ref, core, strict=True)) <= 1e-9 * max(core)


def test_reference_loop_refuses_what_it_does_not_implement() -> None:
    cfg, _ = load_scenario("constant_force", {"outer.damping_mode": "fixed"})
    with pytest.raises(ValueError, match="scheduled"):
        reference_loop.reference_run(cfg, 10)
