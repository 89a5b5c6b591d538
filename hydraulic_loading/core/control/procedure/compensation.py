"""Peak/valley compensation of cyclic steps: the drive's mean and amplitude corrected cycle by cycle so the measured
force reaches the programmed peaks and valleys, the corrections kept per level set and taken up again on a revisit
(what MTS and Instron controllers call peak/valley or amplitude control)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from .spec import Step

Key = tuple[str, float, float, float]  # (waveform, mean, amplitude, frequency): one level set of the programme


def _key(step: Step) -> Key:
    return step.waveform, step.mean, step.amplitude, step.frequency


@dataclass
class _Fit:
    """Least squares of a signal on [1, sin 2 pi phi, cos 2 pi phi] over one cycle: its mean and fundamental."""

    n: float = 0.0
    s: list[float] = field(default_factory=lambda: [0.0] * 8)  # sum 1, y, ys, yc, s, c, ss, cc (sc ~ 0 per cycle)

    def add(self, phase: float, y: float) -> None:
        sn, cs = math.sin(2.0 * math.pi * phase), math.cos(2.0 * math.pi * phase)
        a = self.s
        a[0] += 1.0
        a[1] += y
        a[2] += y * sn
        a[3] += y * cs
        a[4] += sn
        a[5] += cs
        a[6] += sn * sn
        a[7] += cs * cs

    def mean_amplitude(self) -> tuple[float, float] | None:
        n, sy, sys_, syc, ss, sc, sss, scc = self.s
        if n < 8 or sss <= 0.0 or scc <= 0.0:
            return None
        mean = sy / n
        b = (sys_ - mean * ss) / sss
        c = (syc - mean * sc) / scc
        return mean, math.hypot(b, c)


@dataclass
class PeakValleyCompensation:
    """Per level set: the drive's mean and amplitude. Each full-amplitude cycle's measured mean and fundamental
    amplitude (a least-squares fit, so the load cell's noise does not bias the peaks) against the programme's own:
    amplitude x (1 + gain (A_target / A_measured - 1)), mean + gain (M_target - M_measured)."""

    gain: float = 0.7
    drives: dict[Key, tuple[float, float]] = field(default_factory=dict)
    errors_pct: dict[Key, float] = field(default_factory=dict)  # the last cycle's peak/valley error, % of range
    cycles: dict[Key, int] = field(default_factory=dict)
    _measured: _Fit = field(default_factory=_Fit)
    _target: _Fit = field(default_factory=_Fit)

    def drive(self, step: Step) -> Step:
        """The step as it is driven (its corrected mean and amplitude); other steps as they are."""
        if step.kind != "cycles":
            return step
        got = self.drives.get(_key(step))
        return step if got is None else replace(step, mean=got[0], amplitude=got[1])

    def observe(self, step: Step, target: float, phase: float, force: float, cycle_ended: bool) -> None:
        """One sample of a full-amplitude cycle: the programme's F_r and the measured F_1 at ``phase`` cycles;
        at the end of a cycle, the correction."""
        if cycle_ended:
            self._correct(step)
        self._measured.add(phase, force)
        self._target.add(phase, target)

    def restart(self) -> None:
        """A new step (or a pause): the cycle being fitted is dropped."""
        self._measured, self._target = _Fit(), _Fit()

    def _correct(self, step: Step) -> None:
        got, want = self._measured.mean_amplitude(), self._target.mean_amplitude()
        self.restart()
        if got is None or want is None or got[1] <= 0.0 or want[1] <= 0.0:
            return
        key = _key(step)
        mean, amp = self.drives.get(key, (step.mean, step.amplitude))
        (m_meas, a_meas), (m_tgt, a_tgt) = got, want
        peak_err, valley_err = (m_tgt + a_tgt) - (m_meas + a_meas), (m_tgt - a_tgt) - (m_meas - a_meas)
        self.errors_pct[key] = 100.0 * max(abs(peak_err), abs(valley_err)) / (2.0 * a_tgt)
        self.cycles[key] = self.cycles.get(key, 0) + 1
        g = self.gain
        amp = max(0.0, amp * (1.0 + g * (a_tgt / a_meas - 1.0)))
        self.drives[key] = (mean + g * (m_tgt - m_meas), min(amp, 2.0 * abs(step.amplitude)))
