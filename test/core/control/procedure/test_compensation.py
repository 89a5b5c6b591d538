"""Peak/valley compensation on a synthetic loop (a force response with gain 0.8 and a 5 ms lag): it drives each
block to its programmed peaks and valleys within a few cycles and takes a revisited block's correction up again."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hydraulic_loading.core.control.procedure import ProcedureRunner, ProcedureSignals, load_procedure

DT = 2e-4
BLOCKS = """
{pvc}steps:
  - {{ramp: {{level: 500, duration: 0.5}}}}
  - block:
      repeat: 2
      steps:
        - {{name: A, cycles: {{mean: 500, amplitude: 200, frequency: 10, count: 15}}}}
        - {{name: B, cycles: {{mean: 500, amplitude: 400, frequency: 10, count: 15}}}}
"""


def _run(tmp_path: Path, pvc: str) -> tuple[ProcedureRunner, dict[str, list[float]]]:
    path = tmp_path / "p.yaml"
    path.write_text(BLOCKS.format(pvc=pvc))
    r = ProcedureRunner(load_procedure(path))
    force, errors = 0.0, {}
    t, k = 0.0, 0
    peaks: list[float] = []
    while not r.finished and k < 200_000:
        t = k * DT
        force += DT / 5e-3 * (0.8 * r.value(t) - force)  # the loop: gain 0.8, 5 ms lag
        r.advance(DT, ProcedureSignals(t, force, 0.1 + force / 2e4, 2e4, True, 0.5, "none", r.value(t)))
        step = r.procedure.steps[r.index]
        if step.kind == "cycles" and r.state == "running":
            peaks.append(force)
            if len(peaks) * DT >= 1.0 / step.frequency - 1e-9:  # a cycle: its error against the programme
                err = max(abs(max(peaks) - step.mean - step.amplitude), abs(min(peaks) - step.mean + step.amplitude))
                errors.setdefault(f"{r.index}", []).append(100.0 * err / (2.0 * step.amplitude))
                peaks = []
        else:
            peaks = []
        k += 1
    return r, errors


def test_off_it_is_not_there(tmp_path):
    r, errors = _run(tmp_path, "")
    assert r.pvc is None and r.status()["peak_valley_error_pct"] is None
    assert min(e for es in errors.values() for e in es) > 5.0  # the loop alone misses by its gain and lag


def test_each_block_within_1_pct_in_a_few_cycles_and_a_revisited_one_from_its_first(tmp_path):
    r, errors = _run(tmp_path, "peak_valley_compensation: {gain: 0.7}\n")
    blocks = [errors[k] for k in sorted(errors, key=int)]
    assert len(blocks) == 4 and all(len(b) >= 14 for b in blocks)
    for b in blocks[:2]:  # new: within 1 % from some cycle <= 10 on
        assert max(b[9:]) <= 1.0, b
    for b in blocks[2:]:  # revisited: the stored correction from the first cycle (the switch's lag transient aside)
        assert max(b[1:]) <= 1.0 and b[0] <= 2.0, b
    assert r.status()["peak_valley_error_pct"] < 0.5
    # the drive was corrected up to make up the loop's gain (0.8) and its lag at 10 Hz
    for (_, mean, amp, _), (d_mean, d_amp) in r.pvc.drives.items():
        assert abs(d_mean - mean / 0.8) < 0.01 * mean
        assert 1.0 / 0.8 < d_amp / amp < 1.0 / (0.8 * np.cos(np.arctan(2 * np.pi * 10 * 5e-3))) * 1.05
