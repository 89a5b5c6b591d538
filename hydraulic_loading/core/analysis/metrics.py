"""Every reported number is computed here, once (offline runs, node-graph runs and bags alike).

Definitions (E18: the paper gives none):
- load event: the initial approach at t = 0 (0 -> F_r), each step of F_r, each stiffness change;
- overshoot: largest excursion beyond the new level, % of the step size (stiffness change: % of the level);
- rise time: 10 % -> 90 % of the step, from the event (not defined for a stiffness change);
- settling time: from the event until the force enters and stays within +-2 % of the step size
  (stiffness change: +-2 % of the level) up to the next event or the end;
- steady-state error: mean |F_r - F_1| over the last 1 s before the next event or the end; none
  (null) when the force has not settled before that window starts (the window would hold the
  approach or the step itself, not a steady state);
- F_1 is the true contact force K_m (x_p - x_e)+ from the ground truth (what the specimen feels);
  ``headline_measured`` repeats the headline on the load-cell reading, which includes its noise;
- sine: max |e|, mean |e| and std(e) of e = F_r - F_1 for t >= sine_start;
- first contact: first sample with the true piston beyond x_e; impact velocity there; peak contact
  force above the reference within 0.5 s after it.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

SETTLING_BAND = 0.02
STEADY_WINDOW = 1.0
CONTACT_WINDOW = 0.5


@dataclass(frozen=True)
class LoadEvent:
    """A change the force loop must answer: kind 'approach', 'step' or 'stiffness_change'."""

    kind: str
    time: float
    level_before: float
    level_after: float


@dataclass(frozen=True)
class EventMetrics:
    kind: str
    time: float
    level_before: float
    level_after: float
    overshoot_pct: float | None
    rise_time_s: float | None
    settling_time_s: float | None
    steady_state_error_n: float | None


def _none(x: float) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def event_metrics(t: np.ndarray, force: np.ndarray, ref: np.ndarray, ev: LoadEvent, t_end: float) -> EventMetrics:
    """Metrics of one event over [ev.time, t_end)."""
    sel = (t >= ev.time - 1e-12) & (t < t_end - 1e-12)
    ts, fs = t[sel], force[sel]
    if ts.size == 0:
        return EventMetrics(ev.kind, ev.time, ev.level_before, ev.level_after, None, None, None, None)
    a, b = ev.level_before, ev.level_after
    if ev.kind == "stiffness_change":
        scale = abs(b) if b else 1.0
        overshoot = float(np.max(np.abs(fs - b)) / scale * 100.0)
        rise = None
    else:
        scale = abs(b - a) if b != a else 1.0
        direction = 1.0 if b >= a else -1.0
        overshoot = max(0.0, float(np.max(direction * (fs - b))) / scale * 100.0)
        rise = None
        lo, hi = a + 0.1 * (b - a), a + 0.9 * (b - a)
        i10 = np.flatnonzero(direction * (fs - lo) >= 0)
        i90 = np.flatnonzero(direction * (fs - hi) >= 0)
        if i10.size and i90.size:
            rise = float(ts[i90[0]] - ts[i10[0]])
    outside = np.flatnonzero(np.abs(fs - b) > SETTLING_BAND * scale)
    if outside.size == 0:
        settling = 0.0
    elif outside[-1] == fs.size - 1:
        settling = math.inf
    else:
        settling = float(ts[outside[-1] + 1] - ev.time)
    win = (ts >= t_end - STEADY_WINDOW) & (ts >= ev.time)
    settled_before = math.isfinite(settling) and ev.time + settling <= t_end - STEADY_WINDOW + 1e-9
    sse = float(np.mean(np.abs(ref[sel][win] - fs[win]))) if np.any(win) and settled_before else None
    return EventMetrics(ev.kind, ev.time, a, b, overshoot, rise, _none(settling), sse)


def sine_metrics(t: np.ndarray, force: np.ndarray, ref: np.ndarray, start: float) -> dict[str, float | None]:
    """max |e|, mean |e|, std(e) of e = F_r - F_1 for t >= start."""
    sel = t >= start
    if not np.any(sel):
        return {"max_error_n": None, "mean_error_n": None, "std_error_n": None}
    e = ref[sel] - force[sel]
    return {
        "max_error_n": float(np.max(np.abs(e))),
        "mean_error_n": float(np.mean(np.abs(e))),
        "std_error_n": float(np.std(e)),
    }


def contact_metrics(series: dict[str, np.ndarray], force: np.ndarray | None = None) -> dict[str, float | None]:
    """First contact: its time, impact velocity, peak force (default: the true force) above the reference
    within 0.5 s."""
    force = true_force(series) if force is None else force
    t = series["time"]
    inside = np.flatnonzero(series["position"] > series["contact_position_true"])
    if inside.size == 0:
        return {"contact_time_s": None, "impact_velocity_m_s": None, "peak_contact_overshoot_n": None}
    i = int(inside[0])
    win = (t >= t[i]) & (t <= t[i] + CONTACT_WINDOW)
    peak = float(np.max(force[win] - series["force_reference"][win]))
    return {
        "contact_time_s": float(t[i]),
        "impact_velocity_m_s": float(series["velocity"][i]),
        "peak_contact_overshoot_n": max(0.0, peak),
    }


def true_force(series: dict[str, np.ndarray]) -> np.ndarray:
    """The contact force the specimen feels, K_m (x_p - x_e) where positive, from the ground truth."""
    if "stiffness_true" not in series:
        return series["force"]  # no ground truth (a real rig): the load cell is all there is
    gap = series["position"] - series["contact_position_true"]
    out = np.where(gap > 0.0, series["stiffness_true"] * gap, 0.0)
    missing = ~np.isfinite(gap * series["stiffness_true"])
    return np.where(missing, series["force"], out) if missing.any() else out


def rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else float("nan")


def band_rms(x: np.ndarray, dt: float, bands: list[tuple[float, float]]) -> list[float]:
    """RMS of x (its mean removed) in each frequency band [low, high) Hz, from its one-sided spectrum (Parseval:
    the bands' squares add up to x's variance when they cover 0 to the Nyquist frequency)."""
    power = np.abs(np.fft.rfft(x - np.mean(x))) ** 2
    f = np.fft.rfftfreq(x.size, dt)
    return [float(np.sqrt(2.0 * np.sum(power[(f >= lo) & (f < hi)])) / x.size) for lo, hi in bands]


def compute_metrics(
    series: dict[str, np.ndarray], events: list[LoadEvent], sine_start: float | None, headline: dict[str, Any]
) -> dict[str, Any]:
    """The full metrics record of a run: events, sine, contact, estimator, observer, headline."""
    t = series["time"]
    force, ref = true_force(series), series["force_reference"]
    t_last = float(t[-1]) + (float(t[1] - t[0]) if t.size > 1 else 0.0)
    evs = sorted(events, key=lambda e: e.time)

    def on(f: np.ndarray) -> tuple[list[EventMetrics], dict[str, Any] | None]:
        out = [event_metrics(t, f, ref, ev, evs[i + 1].time if i + 1 < len(evs) else t_last)
               for i, ev in enumerate(evs)]
        return out, (sine_metrics(t, f, ref, sine_start) if sine_start is not None else None)

    rows, sine = on(force)
    rows_m, sine_m = on(series["force"])
    contact = contact_metrics(series, force)
    estimator = {
        "stiffness_estimate_n_m": float(series["stiffness_estimate"][-1]),
        "stiffness_true_n_m": float(series["stiffness_true"][-1]),
        "stiffness_error_pct": float(
            (series["stiffness_estimate"][-1] - series["stiffness_true"][-1]) / series["stiffness_true"][-1] * 100
        ),
        "contact_position_estimate_m": float(series["contact_position_estimate"][-1]),
        "contact_position_true_m": float(series["contact_position_true"][-1]),
        "contact_position_error_m": float(
            series["contact_position_estimate"][-1] - series["contact_position_true"][-1]
        ),
    }
    observer = {
        "velocity_rms_error_m_s": rms(series["velocity_estimate"] - series["velocity"]),
        "acceleration_rms_error_m_s2": rms(series["acceleration_estimate"] - series["acceleration"]),
    }
    u = series["valve_voltage"]
    steady = (t >= t_last - STEADY_WINDOW) & (series["in_contact"] > 0.5)
    du = np.diff(u[steady])
    valve = {
        "max_abs_voltage_v": float(np.max(np.abs(u))),
        "all_finite": bool(np.all(np.isfinite(u))),
        # chatter: RMS of u's sample-to-sample change / sqrt(2) (= u's RMS for white chatter) over the last 1 s in contact
        "high_frequency_rms_v": float(np.std(du) / math.sqrt(2.0)) if du.size > 1 else None,
    }
    detections = {
        # contact reported while the true piston is clear of the specimen by more than 10 um
        "false_contact_samples": int(np.count_nonzero((series["in_contact"] > 0.5)
                                                      & (series["position"] < series["contact_position_true"] - 1e-5))),
    }
    head = headline_metrics(rows, sine, contact, headline)
    return {
        "headline": head,
        "headline_measured": headline_metrics(rows_m, sine_m, contact_metrics(series, series["force"]), headline),
        "events": [asdict(r) for r in rows],
        "sine": sine,
        "contact": contact,
        "estimator": estimator,
        "observer": observer,
        "valve": valve,
        "detections": detections,
    }


HEADLINE_KEYS = (
    "overshoot_pct", "rise_time_s", "settling_time_s", "steady_state_error_n",
    "max_error_n", "mean_error_n", "std_error_n", "peak_contact_overshoot_n", "impact_velocity_m_s",
)


def headline_metrics(
    rows: list[EventMetrics], sine: dict[str, Any] | None, contact: dict[str, Any], headline: dict[str, Any]
) -> dict[str, Any]:
    """The paper's table metrics for this case: ``headline = {'event': kind, 'time': t}``."""
    out: dict[str, Any] = dict.fromkeys(HEADLINE_KEYS)
    out["peak_contact_overshoot_n"] = contact["peak_contact_overshoot_n"]
    out["impact_velocity_m_s"] = contact["impact_velocity_m_s"]
    kind = headline.get("event", "approach")
    if kind == "sine":
        out.update(sine or {})
        return out
    at = float(headline.get("time", 0.0))
    match = [r for r in rows if r.kind == kind and abs(r.time - at) < 1e-6]
    if match:
        r = match[0]
        out.update(
            overshoot_pct=r.overshoot_pct, rise_time_s=r.rise_time_s,
            settling_time_s=r.settling_time_s, steady_state_error_n=r.steady_state_error_n,
        )
    return out


def load_events(spectrum_value: Any, step_times: list[float], stiffness_times: list[float],
                start: float = 0.0) -> list[LoadEvent]:
    """The run's events from the spectrum (a callable F_r(t)), its step times and stiffness changes; the
    approach starts with the programme (``start``: after a pre-test zero)."""
    eps = 1e-9
    evs = [LoadEvent("approach", start, 0.0, spectrum_value(start))]
    for ts in step_times:
        evs.append(LoadEvent("step", ts, spectrum_value(ts - eps), spectrum_value(ts)))
    for ts in stiffness_times:
        f = spectrum_value(ts)
        evs.append(LoadEvent("stiffness_change", ts, f, f))
    return evs
