"""`paper --out DIR`: one bag per case and law, overlay plots per case, report.md next to Tables 2-5."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..bags.offline_bag import write_run
from ..paper import CASE_TITLES, claim_verdicts
from ..tables import fmt, grid, paper_table
from .plots import plot_overlay


def write_paper_report(results: dict[str, dict[str, Any]], comparison: dict[str, list[dict[str, Any]]],
                       laws: list[str], out: Path, write_bags: bool = True) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    lines = ["# The paper's four cases: our runs next to Tables 2-5", "",
             "Paper values marked [n] contradict the paper's own text or a physical floor (see the notes).", ""]
    for case, by_law in results.items():
        for law, res in by_law.items():
            if write_bags:
                write_run(res, out / f"{case}_{law}")
    lines.append(paper_table(comparison, laws, markdown=True))
    verdicts = claim_verdicts(comparison)
    lines += ["## The text's claims (variable damping beats fixed) against our runs", "",
              grid(["case", "metric", "claim", "ours fixed", "ours variable", "verdict"],
                   [[v["case"], v["metric"], v["claim"], fmt(v["ours_fixed"]), fmt(v["ours_variable"]), v["verdict"]]
                    for v in verdicts], markdown=True), ""]
    lines += ["## Plots", ""]
    for case, by_law in results.items():
        plots = plot_overlay([(law, res.series) for law, res in by_law.items()], out / "plots" / case)
        lines += [f"### {CASE_TITLES[case]}", ""]
        for name, p in plots.items():
            lines += [f"![{case} {name}](plots/{case}/{p.name})", ""]
    (out / "paper.json").write_text(json.dumps({"cases": comparison, "claims": verdicts}, indent=1, default=str))
    report = out / "report.md"
    report.write_text("\n".join(lines))
    return report
