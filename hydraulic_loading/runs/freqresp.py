"""Stepped-sine frequency-response tests of the rig, offline (issue 14): ``hydraulic-loading freqresp``.

Position loop (free space, the piston mid-stroke, the specimen out of reach):
  closed loop  T(f) = x_p / x_c        a sine on the raw position command (no derivative feed-forward:
                                       a live command), true piston position;
  open loop    L(f) = -u_c / u         a sine d added to the valve input u = u_c + d; u_c is the
                                       controller's answer. Gain and phase margins come from L.
Force loop (in contact): T_F(f) = F_1 / F_r for a sine of ``force_amplitude`` on the scenario's load level,
the true force (the load cell on a rig without ground truth), every loop element running: one run of a
load programme, a dwell for the approach then one sine segment per frequency (``force_program``), offline
or on the node graph (recorded as a bag).

Each position-loop frequency is an independent run from rest (a process pool runs them side by side); the bench is the
scenario's, with its sensors and valve, so the plant may differ from the controller's nominal model
(``--set plant.valve_flow_gain=...`` keeps the controller's). Numbers come from core.analysis.freqresp.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ..core.analysis.freqresp import bandwidth, log_frequencies, loop_margins, measurement_window, phasor
from ..core.bench.plant import BenchPlant
from ..core.config import RigConfig
from ..core.control.position.factory import build_position_controller
from ..core.loop import ObserverStage

FREE_POSITION = 0.05  # m: the piston's mid-stroke for the position-loop test
FREE_CONTACT = 0.9  # m: the specimen moved out of reach


@dataclass(frozen=True)
class TestSignal:
    position_amplitude: float = 2e-4  # m, command sine of the closed-loop test
    injection_amplitude: float = 0.2  # V, valve-input sine of the open-loop test
    force_amplitude: float = 50.0  # N, force-reference sine of the force-loop test
    force_settle: float = 0.6  # s, approach and first contact before the force sine starts


def _position_point(job: tuple[RigConfig, float, TestSignal]) -> dict[str, Any]:
    config, f, sig = job
    dt = config.run.control_period
    plant_p = replace(config.plant, initial_position=FREE_POSITION, contact_position=FREE_CONTACT)
    settle, measure = measurement_window(f)
    n_settle, n_meas = round(settle / dt), round(measure / dt)
    w = 2.0 * math.pi * f
    out: dict[str, Any] = {"frequency_hz": f}
    for test in ("closed", "open"):
        plant = BenchPlant(plant_p, config.sensors, config.valve)
        observer = ObserverStage(config.observer)
        ctrl = build_position_controller(config.inner, dt)
        lim = config.plant.valve_input_limit
        t_s: list[float] = []
        a: list[float] = []
        b: list[float] = []
        for k in range(n_settle + n_meas):
            t = k * dt
            y = plant.measure()
            p_l = y.pressure_a - y.pressure_b
            est = observer.step(dt, y.position)
            cmd = FREE_POSITION + (sig.position_amplitude * math.sin(w * t) if test == "closed" else 0.0)
            u_c = ctrl.step(dt, y.position, est, cmd, p_l).voltage
            d = sig.injection_amplitude * math.sin(w * t) if test == "open" else 0.0
            u = max(-lim, min(lim, u_c + d))
            observer.applied(u, p_l)
            if k >= n_settle:
                t_s.append(t)
                if test == "closed":
                    a.append(cmd)
                    b.append(plant.position)
                else:
                    a.append(u)
                    b.append(u_c)
            plant.step(dt, u)
            plant.time = (k + 1) * dt
        pa, pb = phasor(a, t_s, f), phasor(b, t_s, f)
        out[test] = pb / pa if test == "closed" else -pb / pa
    return out


def force_program(config: RigConfig, frequencies: list[float], sig: TestSignal) -> tuple[dict[str, Any], list[tuple]]:
    """The force-loop test as one load programme: a dwell at the scenario's level (approach and first contact),
    then one sine segment per frequency, each a whole number of periods (so the next starts where it ended).
    Returns the flat overrides (for a scenario, offline or on the graph) and the (f, t_start, t_end) windows
    to correlate (each segment's last whole periods, after its settling periods)."""
    level = config.spectrum.level
    kinds, durations, amplitudes, freqs = ["dwell"], [sig.force_settle], [0.0], [1.0]
    windows = []
    t = sig.force_settle
    for f in frequencies:
        settle, measure = measurement_window(f)
        n_settle, n_measure = math.ceil(settle * f), round(measure * f)
        d = (n_settle + n_measure) / f
        kinds.append("sine")
        durations.append(d)
        amplitudes.append(sig.force_amplitude)
        freqs.append(float(f))
        windows.append((f, t + n_settle / f, t + d))
        t += d
    n = len(kinds)
    over = {"spectrum.kind": "block", "spectrum.level": level, "spectrum.segment_kinds": kinds,
            "spectrum.segment_durations": durations, "spectrum.segment_levels": [level] * n,
            "spectrum.segment_amplitudes": amplitudes, "spectrum.segment_frequencies": freqs,
            "spectrum.segment_repeats": [1] * n, "spectrum.program_repeats": 1,
            "duration": t + 2 * config.run.control_period}
    return over, windows


def force_response(series: dict[str, Any], windows: list[tuple], trips: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """F_1 / F_r at each window of a force-programme run (true force where the bench gives it, else the load
    cell); from the first window the loop did not hold on (the supervisor acted, the SEA left the specimen),
    the rest are not measured."""
    import numpy as np

    from ..core.analysis.metrics import true_force

    t = np.asarray(series["time"])
    force, ref = true_force(series), np.asarray(series["force_reference"])
    acted = min([tr["time"] for tr in trips if tr.get("action") in ("hold", "unload", "stop")], default=math.inf)
    out: list[dict[str, Any]] = []
    for f, t0, t1 in windows:
        sel = (t >= t0 - 1e-9) & (t < t1 - 1e-9)
        if acted < t1 or not sel.any():
            out.append({"frequency_hz": f, "closed": None, "stopped": "supervisor" if acted < t1 else "run ended"})
            break
        if np.min(force[sel]) <= 0.0:
            out.append({"frequency_hz": f, "closed": None, "stopped": "lost contact"})
            break
        out.append({"frequency_hz": f, "closed": phasor(force[sel], t[sel], f) / phasor(ref[sel], t[sel], f)})
    return out


def offline_force_run(config: RigConfig, overrides: dict[str, Any]) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """The force programme offline: (series, trips)."""
    from .offline import simulate

    res = simulate(config.with_values(overrides))
    return res.series, res.extra["trips"]


def _pool_map(fn: Callable, jobs: list, workers: int | None, progress: Callable | None) -> list[dict[str, Any]]:
    results: list[dict[str, Any]] = []
    if workers == 1:
        for i, job in enumerate(jobs):
            results.append(fn(job))
            if progress:
                progress(i + 1, len(jobs), "frequencies")
        return results
    with ProcessPoolExecutor(max_workers=workers) as pool:
        for i, r in enumerate(pool.map(fn, jobs)):
            results.append(r)
            if progress:
                progress(i + 1, len(jobs), "frequencies")
    return results


def _db(z: complex) -> float:
    return 20.0 * math.log10(abs(z))


def _deg(values: list[complex]) -> list[float]:
    """Phases in degrees, unwrapped along frequency (a Bode plot's continuous phase)."""
    import numpy as np

    return [float(x) for x in np.degrees(np.unwrap(np.angle(np.asarray(values, dtype=complex))))]


def run_freqresp(config: RigConfig, loops: tuple[str, ...] = ("position", "force"), low: float = 2.0,
                 high: float = 300.0, count: int = 24, signal: TestSignal | None = None, jobs: int | None = None,
                 progress: Callable | None = None, force_runner: Callable | None = None) -> dict[str, Any]:
    """The Bode data and the summary (bandwidths, margins) of the chosen loops. ``force_runner(config,
    overrides) -> (series, trips)`` runs the force programme (default offline; the CLI's --ros: the graph)."""
    sig = signal or TestSignal()
    freqs = log_frequencies(low, high, count)
    doc: dict[str, Any] = {"frequencies_hz": freqs, "position_law": config.inner.resolved_law,
                           "valve_natural_frequency_hz": config.valve.natural_frequency}
    if "position" in loops:
        pts = _pool_map(_position_point, [(config, f, sig) for f in freqs], jobs, progress)
        closed = [p["closed"] for p in pts]
        open_ = [p["open"] for p in pts]
        m = loop_margins(freqs, open_)
        doc["position"] = {
            "closed_db": [_db(z) for z in closed], "closed_deg": _deg(closed),
            "open_db": [_db(z) for z in open_], "open_deg": _deg(open_),
            "bandwidth_hz": bandwidth(freqs, [abs(z) for z in closed]),
            "gain_margin_db": m.gain_margin_db, "phase_margin_deg": m.phase_margin_deg,
            "crossover_hz": m.crossover_rad_s / (2 * math.pi),
            "phase_crossover_hz": m.phase_crossover_rad_s / (2 * math.pi),
        }
    if "force" in loops:
        f_freqs = [f for f in freqs if f <= 100.0]
        over, windows = force_program(config, f_freqs, sig)
        series, trips = (force_runner or offline_force_run)(config, over)
        pts = force_response(series, windows, trips)
        ok = [p for p in pts if p["closed"] is not None]
        bw = bandwidth([p["frequency_hz"] for p in ok], [abs(p["closed"]) for p in ok]) if ok else math.nan
        doc["force"] = {
            "frequencies_hz": [p["frequency_hz"] for p in ok],
            "closed_db": [_db(p["closed"]) for p in ok], "closed_deg": _deg([p["closed"] for p in ok]),
            # not crossed before the loop stopped holding: the bandwidth is at least the last frequency held
            "bandwidth_hz": None if math.isnan(bw) else bw,
            "bandwidth_at_least_hz": ok[-1]["frequency_hz"] if ok and math.isnan(bw) else None,
            "peak_db": max(_db(p["closed"]) for p in ok) if ok else None,
            # the supervisor acted (hold, unload, stop) or the SEA left the specimen: out of the loop's range
            "stopped_at_hz": [p["frequency_hz"] for p in pts if p["closed"] is None]
                             + [f for f in f_freqs if f > pts[-1]["frequency_hz"]] if pts else [],
            "stopped_by": sorted({p["stopped"] for p in pts if p["closed"] is None}),
        }
    return doc


def plot_bode(doc: dict[str, Any], path: Path) -> Path:
    """Bode plot PNG: magnitude and phase of every measured response, margins marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_m, ax_p) = plt.subplots(2, 1, sharex=True, figsize=(8, 6.5))
    f = doc["frequencies_hz"]
    if "position" in doc:
        pos = doc["position"]
        ax_m.semilogx(f, pos["open_db"], "o-", ms=3, label="position loop, open L = -u_c/u")
        ax_p.semilogx(f, pos["open_deg"], "o-", ms=3)
        ax_m.semilogx(f, pos["closed_db"], "s-", ms=3, label=f"position loop, closed x_p/x_c (-3 dB {pos['bandwidth_hz']:.1f} Hz)")
        ax_p.semilogx(f, pos["closed_deg"], "s-", ms=3)
        title = (f"gain margin {pos['gain_margin_db']:.1f} dB at {pos['phase_crossover_hz']:.0f} Hz, "
                 f"phase margin {pos['phase_margin_deg']:.0f} deg at {pos['crossover_hz']:.0f} Hz")
        ax_m.set_title(f"{doc['position_law']} position law, valve {doc['valve_natural_frequency_hz']:g} Hz: {title}",
                       fontsize=9)
    if "force" in doc and doc["force"]["frequencies_hz"]:
        fo = doc["force"]
        bw = (f"-3 dB {fo['bandwidth_hz']:.1f} Hz" if fo["bandwidth_hz"] is not None
              else f"holds to {fo['bandwidth_at_least_hz']:.0f} Hz")
        ax_m.semilogx(fo["frequencies_hz"], fo["closed_db"], "^-", ms=3, label=f"force loop, closed F_1/F_r ({bw})")
        ax_p.semilogx(fo["frequencies_hz"], fo["closed_deg"], "^-", ms=3)
    ax_m.axhline(0.0, color="k", lw=0.6)
    ax_m.axhline(-3.0, color="k", lw=0.6, ls=":")
    ax_p.axhline(-180.0, color="k", lw=0.6)
    ax_m.set_ylabel("magnitude (dB)")
    ax_p.set_ylabel("phase (deg)")
    ax_p.set_xlabel("frequency (Hz)")
    ax_m.legend(fontsize=8)
    for ax in (ax_m, ax_p):
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
