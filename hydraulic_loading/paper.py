"""The seed paper's printed Tables 2-5, what its text claims, and the comparison with our runs."""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from .core.params import PlantParams

CASES = ("constant_force", "stiffness_change", "step_spectrum", "sine")
CASE_TITLES = {
    "constant_force": "4.1 constant 1000 N (Table 2)",
    "stiffness_change": "4.2 stiffness change at 5 s (Table 3)",
    "step_spectrum": "4.3 step 1000 -> 1500 N at 5 s (Table 4)",
    "sine": "4.4 sine 1000 + 500 sin(2 pi t) N (Table 5)",
}
METRIC_ROWS = {
    "constant_force": ("overshoot_pct", "steady_state_error_n", "rise_time_s", "settling_time_s"),
    "stiffness_change": ("overshoot_pct", "steady_state_error_n", "rise_time_s", "settling_time_s"),
    "step_spectrum": ("overshoot_pct", "steady_state_error_n", "rise_time_s", "settling_time_s"),
    "sine": ("max_error_n", "mean_error_n", "std_error_n"),
}

# ours only (the paper prints none): the first contact and the estimator's end values
EXTRA_ROWS = ("contact_time_s", "impact_velocity_m_s", "peak_contact_overshoot_n", "stiffness_error_pct",
              "contact_position_error_mm")

# the runs `paper` makes: the paper's laws as published (no protection acts), the same laws with the default
# protections (approach to contact at limited speed, core.control.force.approach), and ours
PAPER_RUNS = ("fixed", "variable", "fixed_protected", "variable_protected", "scheduled")


def run_overrides(run: str) -> dict[str, Any]:
    """Parameter overrides of one of PAPER_RUNS: '<law>' or '<law>_protected'."""
    law, _, protected = run.partition("_")
    over: dict[str, Any] = {"outer.damping_mode": law}
    if law in ("fixed", "variable") and not protected:
        over["safety.enforce"] = False  # as published: every trip only indicates, no protection acts
    return over


def _metric(metrics: dict[str, Any], name: str) -> Any:
    if name in metrics["headline"]:
        return metrics["headline"][name]
    if name in metrics["contact"]:
        return metrics["contact"][name]
    est = metrics["estimator"]
    if name == "contact_position_error_mm":
        return est["contact_position_error_m"] * 1e3
    return est.get(name)


# printed values: (traditional = fixed, variable damping)
TABLES: dict[str, dict[str, tuple[float, float]]] = {
    "constant_force": {
        "overshoot_pct": (2.06, 1.59), "steady_state_error_n": (0.003, 0.010),
        "rise_time_s": (0.01, 0.015), "settling_time_s": (0.5, 1.2),
    },
    "stiffness_change": {
        "overshoot_pct": (3.14, 2.37), "steady_state_error_n": (0.002, 0.010),
        "rise_time_s": (0.008, 0.009), "settling_time_s": (0.4, 0.8),
    },
    "step_spectrum": {
        "overshoot_pct": (0.99, 1.60), "steady_state_error_n": (0.005, 0.02),
        "rise_time_s": (0.009, 0.011), "settling_time_s": (0.6, 1.4),
    },
    "sine": {"max_error_n": (1.75, 1.16), "mean_error_n": (0.85, 0.45), "std_error_n": (0.47, 0.29)},
}

# what the text claims of variable vs fixed (True: variable is lower/better), E16
TEXT_CLAIMS: dict[str, dict[str, str]] = {
    "constant_force": {
        "overshoot_pct": "variable lower (15.9 N vs 20.6 N, -22.8 %)",
        "steady_state_error_n": "variable 70 % lower",
        "rise_time_s": "variable faster ('improved response speed')",
        "settling_time_s": "variable settles in 0.5 s vs 1.2 s",
    },
    "stiffness_change": {
        "overshoot_pct": "variable 24.5 % lower",
        "steady_state_error_n": "variable better ('improved steady-state accuracy')",
        "settling_time_s": "variable 50 % shorter",
    },
    "step_spectrum": {
        "overshoot_pct": "variable lower", "rise_time_s": "variable faster",
        "settling_time_s": "variable faster", "steady_state_error_n": "variable better",
    },
    "sine": {
        "max_error_n": "variable 33.7 % lower", "mean_error_n": "variable 47.1 % lower",
        "std_error_n": "variable 66.7 % lower (the table gives -38 %)",
    },
}


def max_valve_speed(p: PlantParams) -> float:
    """Steady free-space speed at full valve opening: A_p v = k_t u_max sqrt(P_s - B_p v / A_p)."""
    a, b = p.piston_area, p.viscous_damping / p.piston_area
    g = p.valve_flow_gain * p.valve_input_limit
    # a^2 v^2 = g^2 (P_s - b v)  ->  a^2 v^2 + g^2 b v - g^2 P_s = 0
    qa, qb, qc = a * a, g * g * b, -g * g * p.supply_pressure
    return (-qb + (qb * qb - 4 * qa * qc) ** 0.5) / (2 * qa)


def physical_floors(case: str, p: PlantParams) -> dict[str, tuple[float, str]]:
    """Lower bounds no controller can beat (E17): metric -> (floor, why)."""
    k_m = p.combined_stiffness
    v = max_valve_speed(p)
    out: dict[str, tuple[float, str]] = {}
    step = {"constant_force": 1000.0, "step_spectrum": 500.0}.get(case)
    if step:
        out["rise_time_s"] = (0.8 * step / (k_m * v), f"0.8 x {step:g} N / (K_m x {v:.2f} m/s valve speed)")
    if case == "stiffness_change":
        k2 = (p.sea_stiffness * 1.5e5) / (p.sea_stiffness + 1.5e5)
        out["overshoot_pct"] = ((k2 / k_m - 1) * 100, "F_1 jumps with K_m at fixed position")
    return out


def contradictions(case: str) -> dict[str, tuple[bool, bool]]:
    """metric -> (fixed value marked, variable value marked): the table contradicts its text."""
    table, claims = TABLES[case], TEXT_CLAIMS[case]
    out = {}
    for metric, (fixed, variable) in table.items():
        if metric in claims and not variable < fixed:
            out[metric] = (True, True)
    if case == "sine":
        out["std_error_n"] = (False, True)  # the text's -66.7 % is really -38 %
    return out


def relative_change(fixed: float | None, variable: float | None) -> float | None:
    """(variable - fixed) / fixed in %."""
    if fixed is None or variable is None or fixed == 0:
        return None
    return (variable - fixed) / abs(fixed) * 100.0


def compare_case(case: str, ours: dict[str, dict[str, Any]], plant: PlantParams) -> list[dict[str, Any]]:
    """Rows of one case: metric, paper values with marks, ours per damping law, relative changes."""
    rows = []
    floors = physical_floors(case, plant)
    contra = contradictions(case)
    for metric in METRIC_ROWS[case]:
        pf, pv = TABLES[case][metric]
        marks = []
        if metric in contra:
            marks.append("contradicts text")
        if metric in floors and min(pf, pv) < floors[metric][0]:
            marks.append(f"below physical floor {floors[metric][0]:.4g} ({floors[metric][1]})")
        row = {
            "metric": metric,
            "paper_fixed": pf,
            "paper_variable": pv,
            "paper_change_pct": relative_change(pf, pv),
            "paper_marks": marks,
            "text_claim": TEXT_CLAIMS[case].get(metric),
        }
        for law, metrics in ours.items():
            row[f"ours_{law}"] = _metric(metrics, metric)
        row["ours_change_pct"] = relative_change(row.get("ours_fixed"), row.get("ours_variable"))
        row["ours_scheduled_change_pct"] = relative_change(row.get("ours_fixed"), row.get("ours_scheduled"))
        rows.append(row)
    for metric in EXTRA_ROWS:
        row = {"metric": metric, "paper_fixed": None, "paper_variable": None, "paper_change_pct": None,
               "paper_marks": [], "text_claim": None}
        for law, metrics in ours.items():
            row[f"ours_{law}"] = _metric(metrics, metric)
        row["ours_change_pct"] = row["ours_scheduled_change_pct"] = None
        rows.append(row)
    return rows


def claim_verdicts(comparison: dict[str, list[dict[str, Any]]]) -> list[dict[str, Any]]:
    """Each text claim 'variable beats fixed on X' against our runs: reproduced or not."""
    out = []
    for case, rows in comparison.items():
        for r in rows:
            if not r.get("text_claim"):
                continue
            fixed, variable = r.get("ours_fixed"), r.get("ours_variable")
            if fixed is None or variable is None:
                verdict = "not measurable"
            else:
                verdict = "reproduced" if variable < fixed else "not reproduced"
            out.append({"case": case, "metric": r["metric"], "claim": r["text_claim"], "ours_fixed": fixed,
                        "ours_variable": variable, "verdict": verdict})
    return out


# -- running the comparison (offline on a process pool, or on the node graph) -----------------------
def _paper_job(job: tuple[str, str, dict[str, Any]]) -> tuple[str, str, Any]:
    from .runs.offline import simulate
    from .scenarios import load_scenario

    case, law, overrides = job
    config, _ = load_scenario(case, {**run_overrides(law), **overrides})
    return case, law, simulate(config)


def run_paper_cases(
    laws: list[str], overrides: dict[str, Any], progress: Callable[[float, float, str], None] | None = None
) -> dict[str, dict[str, Any]]:
    """All four cases under each law, in parallel over the cores; case -> law -> RunResult."""
    jobs = [(case, law, overrides) for case in CASES for law in laws]
    results: dict[str, dict[str, Any]] = {}
    workers = min(len(jobs), os.cpu_count() or 1)
    with ProcessPoolExecutor(max_workers=workers) as pool:
        for i, (case, law, res) in enumerate(pool.map(_paper_job, jobs), start=1):
            results.setdefault(case, {})[law] = res
            if progress:
                progress(i, len(jobs), "runs")
    return results


def run_paper_cases_on_graph(laws: list[str], overrides: dict[str, Any], out: Path,
                             progress: Callable[[float, float, str], None] | None = None) -> dict[str, dict[str, Any]]:
    """All four cases under each law on the node graph, each recorded as a bag under ``out``."""
    from .runs.graph import run_on_graph
    from .scenarios import load_scenario

    results: dict[str, dict[str, Any]] = {}
    total = len(CASES) * len(laws)
    for i, (case, law) in enumerate(((c, lw) for c in CASES for lw in laws), start=1):
        over = {**run_overrides(law), **overrides}
        config, path = load_scenario(case, over)
        run_dir = out / f"{case}_{law}"
        run_dir.mkdir(parents=True)
        results.setdefault(case, {})[law] = run_on_graph(config, path, over, "lockstep", False, run_dir, record=True)
        if progress:
            progress(i, total, "runs")
    return results
