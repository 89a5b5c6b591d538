"""Plain-text and markdown tables of metrics (numerics stay in core.analysis.metrics)."""

from __future__ import annotations

from typing import Any

from .paper import CASE_TITLES, CASES

UNITS = {
    "overshoot_pct": "%", "rise_time_s": "s", "settling_time_s": "s", "steady_state_error_n": "N",
    "max_error_n": "N", "mean_error_n": "N", "std_error_n": "N",
    "peak_contact_overshoot_n": "N", "impact_velocity_m_s": "m/s", "contact_time_s": "s",
    "stiffness_error_pct": "%", "contact_position_error_mm": "mm",
}


def fmt(x: Any, digits: int = 4) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, float):
        return f"{x:.{digits}g}"
    return str(x)


def grid(header: list[str], rows: list[list[str]], markdown: bool = False) -> str:
    """Aligned columns; with ``markdown`` a pipe table."""
    if markdown:
        lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
        lines += ["| " + " | ".join(r) + " |" for r in rows]
        return "\n".join(lines)
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(header)]
    out = ["  ".join(h.ljust(w) for h, w in zip(header, widths, strict=False))]
    out.append("  ".join("-" * w for w in widths))
    out += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=False)) for r in rows]
    return "\n".join(out)


def _ran(summary: dict[str, Any]) -> str:
    ran, duration = summary.get("ran_s"), summary["duration_s"]
    if ran is None or abs(ran - duration) < 1e-9 * max(1.0, duration):
        return f"{duration:g} s"
    return f"{ran:g} of {duration:g} s"


def run_table(summary: dict[str, Any]) -> str:
    """A readable table of one run: headline, events, estimator, observer."""
    lines = [
        f"scenario {summary['scenario']}  damping {summary['damping']}  period {summary['control_period_s'] * 1e3:g} ms  "
        f"duration {_ran(summary)}  wall {summary['wall_time_s']:.2f} s  "
        f"({fmt(summary['real_time_factor'], 3)}x real time)",
        "",
        grid(["headline metric", "value", "unit"],
             [[k, fmt(v), UNITS.get(k, "")] for k, v in summary["headline"].items()]),
        "",
        grid(
            ["event", "t (s)", "from (N)", "to (N)", "overshoot %", "rise (s)", "settling (s)", "ss error (N)"],
            [[e["kind"], fmt(e["time"]), fmt(e["level_before"]), fmt(e["level_after"]), fmt(e["overshoot_pct"]),
              fmt(e["rise_time_s"]), fmt(e["settling_time_s"]), fmt(e["steady_state_error_n"])]
             for e in summary["events"]],
        ),
        "",
    ]
    est, obs = summary["estimator"], summary["observer"]
    lines.append(
        f"estimator: K_m_hat {est['stiffness_estimate_n_m']:.1f} N/m (true {est['stiffness_true_n_m']:.1f}, "
        f"{est['stiffness_error_pct']:+.2f} %), x_e_hat {est['contact_position_estimate_m'] * 1e3:.3f} mm "
        f"(true {est['contact_position_true_m'] * 1e3:.3f} mm)"
    )
    lines.append(
        f"observer: velocity RMS error {obs['velocity_rms_error_m_s']:.3g} m/s, "
        f"acceleration RMS error {obs['acceleration_rms_error_m_s2']:.3g} m/s^2"
    )
    if "position_law" in summary:
        valve = summary.get("valve_natural_frequency_hz")
        valve_text = "static valve" if valve is None or valve == float("inf") else f"{valve:g} Hz servo valve"
        v = summary.get("valve") or {}
        lines.append(f"position law: {summary['position_law']} ({valve_text}); valve |u| max "
                     f"{fmt(v.get('max_abs_voltage_v'))} V, HF RMS in steady contact {fmt(v.get('high_frequency_rms_v'))} V")
    return "\n".join(lines)


def paper_table(comparison: dict[str, list[dict[str, Any]]], laws: list[str], markdown: bool = False) -> str:
    """All cases side by side with the paper's tables; marks explained below each case."""
    out = []
    for case in CASES:
        if case not in comparison:
            continue
        rows, notes = [], []
        for r in comparison[case]:
            mark = ""
            if r["paper_marks"]:
                notes.append(f"  [{len(notes) + 1}] {r['metric']}: " + "; ".join(r["paper_marks"]))
                mark = f" [{len(notes)}]"
            cells = [r["metric"], fmt(r["paper_fixed"]) + mark, fmt(r["paper_variable"]) + mark,
                     fmt(r["paper_change_pct"], 3)]
            cells += [fmt(r.get(f"ours_{law}")) for law in laws]
            cells.append(fmt(r["ours_change_pct"], 3))
            if "scheduled" in laws:
                cells.append(fmt(r["ours_scheduled_change_pct"], 3))
            rows.append(cells)
        header = ["metric", "paper fixed", "paper variable", "paper chg %"]
        header += [f"ours {law.replace('_', ' ')}" for law in laws] + ["var vs fixed %"]
        if "scheduled" in laws:
            header.append("scheduled vs fixed %")
        out.append(("### " if markdown else "== ") + CASE_TITLES[case])
        out.append(grid(header, rows, markdown))
        if notes:
            out.append("\n".join(notes))
        out.append("")
    return "\n".join(out)
