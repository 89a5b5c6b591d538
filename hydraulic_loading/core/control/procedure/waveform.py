"""F_r of one step at its own time tau: the waveforms and their derivatives (what the law may feed forward)."""

from __future__ import annotations

import math

from .spec import Step

Derivatives = tuple[float, float, float, float]


def step_duration(step: Step) -> float:
    """The step's natural length in s (inf: it runs until an end condition)."""
    if step.kind == "ramp":
        return step.duration
    if step.kind == "dwell":
        return step.duration if step.duration > 0.0 else math.inf
    if step.kind == "cycles":
        return step.total_cycles / step.frequency if step.count else math.inf
    assert step.history is not None
    return step.repeat * (step.history.times[-1] - step.history.times[0])


def _shape(waveform: str, phase: float) -> tuple[float, float, float, float]:
    """The unit waveform and its derivatives per unit phase (phase in cycles): sine and triangle start at the mean
    rising, haversine at the valley."""
    tau = 2.0 * math.pi
    if waveform == "sine":
        s, c = math.sin(tau * phase), math.cos(tau * phase)
        return s, tau * c, -tau * tau * s, -tau**3 * c
    if waveform == "haversine":
        s, c = math.sin(tau * phase), math.cos(tau * phase)
        return -c, tau * s, tau * tau * c, -tau**3 * s
    p = phase % 1.0  # triangle: 0 -> 1 -> -1 -> 0
    if p < 0.25:
        return 4.0 * p, 4.0, 0.0, 0.0
    if p < 0.75:
        return 2.0 - 4.0 * p, -4.0, 0.0, 0.0
    return 4.0 * p - 4.0, 4.0, 0.0, 0.0


def taper(step: Step, cycle_phase: float) -> tuple[float, float]:
    """The amplitude's scale and its rate per cycle at ``cycle_phase`` cycles into the step."""
    if step.taper_in and cycle_phase < step.taper_in:
        return cycle_phase / step.taper_in, 1.0 / step.taper_in
    if step.count and step.taper_out:
        into = cycle_phase - step.taper_in - step.count
        if into > 0.0:
            return max(0.0, 1.0 - into / step.taper_out), -1.0 / step.taper_out
    return 1.0, 0.0


def step_value(step: Step, tau: float, start: float) -> Derivatives:
    """F_r and its first three time derivatives ``tau`` s into ``step``, which began at F_r = ``start``."""
    if step.kind == "ramp":
        if tau >= step.duration:
            return step.level, 0.0, 0.0, 0.0
        rate = (step.level - start) / step.duration
        return start + rate * tau, rate, 0.0, 0.0
    if step.kind == "dwell":
        return (start if math.isnan(step.level) else step.level), 0.0, 0.0, 0.0
    if step.kind == "cycles":
        f = step.frequency
        phase = f * tau
        if step.count and phase >= step.total_cycles:
            return step.end_level(start), 0.0, 0.0, 0.0
        y, y1, y2, y3 = _shape(step.waveform, phase)
        scale, rate = taper(step, phase)
        a = step.amplitude
        # d/dt (scale(t) y(t)) with scale linear in phase: the taper's own rate enters the first derivative only
        return (step.mean + a * scale * y, a * f * (scale * y1 + rate * y), a * f * f * scale * y2,
                a * f**3 * scale * y3)
    history = step.history
    assert history is not None
    length = history.times[-1] - history.times[0]
    local = min(tau, step.repeat * length)
    if local >= step.repeat * length:
        return history.forces[-1], 0.0, 0.0, 0.0
    f, d1, _, _ = history.derivatives(history.times[0] + (local % length if length > 0 else 0.0))
    return f, d1, 0.0, 0.0


def full_cycles(step: Step, tau: float) -> tuple[int, int, int]:
    """(taper-in, full-amplitude, taper-out) cycles completed ``tau`` s into a cycles step."""
    if step.kind != "cycles":
        return 0, 0, 0
    n = math.floor(step.frequency * tau + 1e-9)
    if step.count:
        n = min(n, step.total_cycles)
    ti = min(n, step.taper_in)
    full = n - ti if not step.count else min(n - ti, step.count)
    out = max(0, n - ti - full)
    return ti, full, out
