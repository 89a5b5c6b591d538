"""Plots of a run's series (matplotlib, Agg backend: no display needed). Numerics stay in core.analysis.metrics."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

SIZE = (10.0, 6.0)
DPI = 100  # 1000 x 600 px

PLOTS = ("force", "position", "valve", "observer", "estimator", "damping")


def _save(fig: plt.Figure, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_run(series: dict[str, np.ndarray], out: Path, title: str = "") -> dict[str, Path]:
    """Write the six standard plots of one run into ``out``; returns name -> PNG path."""
    out.mkdir(parents=True, exist_ok=True)
    t = series["time"]
    paths = {}

    fig, (a, b) = plt.subplots(2, 1, figsize=SIZE, sharex=True)
    a.plot(t, series["force_reference"], "k--", lw=1, label="F_r reference")
    a.plot(t, series["force"], lw=1, label="F_1 measured")
    a.set_ylabel("force (N)")
    a.legend(loc="best")
    a.set_title(f"{title} force tracking".strip())
    b.plot(t, series["force_reference"] - series["force"], lw=1, color="C3")
    b.set_ylabel("F_r - F_1 (N)")
    b.set_xlabel("time (s)")
    paths["force"] = _save(fig, out / "force.png")

    fig, ax = plt.subplots(figsize=SIZE)
    ax.plot(t, series["position"] * 1e3, lw=1, label="x_p piston (truth)")
    ax.plot(t, series["position_command"] * 1e3, "--", lw=1, label="x_c shaped command")
    ax.plot(t, series["raw_position_command"] * 1e3, ":", lw=1, label="x_r + e raw command")
    ax.plot(t, series["contact_position_true"] * 1e3, "k", lw=0.8, label="x_e contact (truth)")
    ax.plot(t, series["contact_position_estimate"] * 1e3, "k:", lw=0.8, label="x_e_hat estimate")
    ax.set_ylabel("position (mm)")
    ax.set_xlabel("time (s)")
    ax.legend(loc="best")
    ax.set_title(f"{title} piston position, command and contact position".strip())
    paths["position"] = _save(fig, out / "position.png")

    fig, ax = plt.subplots(figsize=SIZE)
    ax.plot(t, series["valve_voltage"], lw=0.8)
    ax.set_ylabel("valve command u (V)")
    ax.set_xlabel("time (s)")
    ax.set_title(f"{title} servo-valve command".strip())
    paths["valve"] = _save(fig, out / "valve.png")

    fig, (a, b) = plt.subplots(2, 1, figsize=SIZE, sharex=True)
    a.plot(t, series["velocity"], lw=1, label="x2 truth")
    a.plot(t, series["velocity_estimate"], "--", lw=1, label="x2_hat RBF observer")
    a.set_ylabel("velocity (m/s)")
    a.legend(loc="best")
    a.set_title(f"{title} observer estimates against ground truth".strip())
    b.plot(t, series["acceleration"], lw=1, label="x3 truth")
    b.plot(t, series["acceleration_estimate"], "--", lw=1, label="x3_hat")
    b.set_ylabel("acceleration (m/s^2)")
    b.set_xlabel("time (s)")
    b.legend(loc="best")
    paths["observer"] = _save(fig, out / "observer.png")

    fig, (a, b) = plt.subplots(2, 1, figsize=SIZE, sharex=True)
    a.plot(t, series["stiffness_true"], "k", lw=1, label="K_m truth")
    a.plot(t, series["stiffness_estimate"], lw=1, label="K_m_hat")
    a.set_ylabel("stiffness (N/m)")
    a.legend(loc="best")
    a.set_title(f"{title} environment estimate".strip())
    b.plot(t, series["contact_position_true"] * 1e3, "k", lw=1, label="x_e truth")
    b.plot(t, series["contact_position_estimate"] * 1e3, lw=1, label="x_e_hat")
    b.set_ylabel("contact position (mm)")
    b.set_xlabel("time (s)")
    b.legend(loc="best")
    paths["estimator"] = _save(fig, out / "estimator.png")

    fig, ax = plt.subplots(figsize=SIZE)
    ax.plot(t, series["damping"], lw=0.8)
    ax.set_yscale("log")
    ax.set_ylabel("B_d (N s/m)")
    ax.set_xlabel("time (s)")
    ax.set_title(f"{title} impedance damping".strip())
    paths["damping"] = _save(fig, out / "damping.png")
    return paths


def plot_overlay(runs: list[tuple[str, dict[str, np.ndarray]]], out: Path) -> dict[str, Path]:
    """Force, force error, position and valve of several runs on a shared time axis."""
    out.mkdir(parents=True, exist_ok=True)
    paths = {}
    specs = [
        ("force", "force_reference", lambda s: s["force"], "F_1 (N)"),
        ("force_error", None, lambda s: s["force_reference"] - s["force"], "F_r - F_1 (N)"),
        ("position", None, lambda s: s["position"] * 1e3, "x_p (mm)"),
        ("valve", None, lambda s: s["valve_voltage"], "u (V)"),
    ]
    for name, ref, fn, label in specs:
        fig, ax = plt.subplots(figsize=SIZE)
        if ref:
            ax.plot(runs[0][1]["time"], runs[0][1][ref], "k--", lw=1, label="F_r reference")
        for run_label, s in runs:
            ax.plot(s["time"], fn(s), lw=1, label=run_label)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(label)
        ax.legend(loc="best")
        paths[name] = _save(fig, out / f"overlay_{name}.png")
    return paths


def plot_rainflow(rainflow: dict, out: Path, title: str = "") -> Path:
    """The rainflow count of the measured force: cycles per range beside the programme's, and the range–mean
    matrix (``core.analysis.fatigue.fatigue_summary``'s histograms)."""
    out.mkdir(parents=True, exist_ok=True)
    fig, (a, b) = plt.subplots(1, 2, figsize=SIZE)
    rh = rainflow["range_histogram"]
    edges = np.asarray(rh["edges_n"])
    width = np.diff(edges)
    a.bar(edges[:-1], rh["applied"], width=0.45 * width, align="edge", label="measured F_1")
    a.bar(edges[:-1] + 0.5 * width, rh["programmed"], width=0.45 * width, align="edge", label="programme F_r")
    a.set_xlabel("cycle range (N)")
    a.set_ylabel("cycles")
    a.legend(loc="best")
    a.set_title(f"{title} rainflow: {rainflow['cycles_applied']:g} cycles applied".strip())
    h = rainflow["histogram"]
    counts = np.asarray(h["counts"])
    if counts.size:
        re_, me = np.asarray(h["range_edges_n"]), np.asarray(h["mean_edges_n"])
        im = b.pcolormesh(me, re_, np.ma.masked_equal(counts, 0.0), shading="flat", cmap="viridis")
        fig.colorbar(im, ax=b, label="cycles")
    b.set_xlabel("cycle mean (N)")
    b.set_ylabel("cycle range (N)")
    b.set_title(f"range-mean matrix (gate {rainflow['gate_n']:.3g} N = {rainflow['gate_sigmas']:g} sigma)")
    return _save(fig, out / "rainflow.png")
