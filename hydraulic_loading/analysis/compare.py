"""`hydraulic-loading compare BAG...`: metrics side by side with the change against the first bag, overlays."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..core.analysis.metrics import HEADLINE_KEYS
from ..paper import relative_change
from ..tables import fmt, grid
from .analyze import analyze_bag


def label_of(summary: dict[str, Any], i: int) -> str:
    return f"{i + 1}: {summary['scenario']}/{summary['damping']}/{summary['manifest'].get('source')}"


def compare_bags(paths: list[Path]) -> dict[str, Any]:
    results = [analyze_bag(p) for p in paths]
    labels = [label_of(r["summary"], i) for i, r in enumerate(results)]
    rows = []
    for key in HEADLINE_KEYS:
        vals = [r["summary"]["headline"].get(key) for r in results]
        if all(v is None for v in vals):
            continue
        rows.append({"metric": key, "values": vals, "change_pct": [relative_change(vals[0], v) for v in vals]})
    for key in ("stiffness_error_pct", "contact_position_error_m"):
        vals = [r["summary"]["estimator"][key] for r in results]
        rows.append({"metric": key, "values": vals, "change_pct": [relative_change(vals[0], v) for v in vals]})
    return {"bags": [str(p) for p in paths], "labels": labels, "rows": rows, "_results": results}


def compare_markdown(cmp: dict[str, Any]) -> str:
    header = ["metric"] + [f"{lab}" for lab in cmp["labels"]] + [f"change vs 1 ({lab.split(':')[0]})" for lab in cmp["labels"][1:]]
    body = [[r["metric"]] + [fmt(v) for v in r["values"]] + [fmt(c, 3) for c in r["change_pct"][1:]] for r in cmp["rows"]]
    return grid(header, body, markdown=True)


def write_comparison(cmp: dict[str, Any], out: Path) -> Path:
    from .plots import plot_overlay

    out.mkdir(parents=True, exist_ok=True)
    plots = plot_overlay([(lab, r["series"]) for lab, r in zip(cmp["labels"], cmp["_results"], strict=True)], out)
    (out / "compare.json").write_text(json.dumps({k: v for k, v in cmp.items() if k != "_results"}, indent=1, default=str))
    lines = ["# Comparison", "", *[f"{i + 1}. `{b}`" for i, b in enumerate(cmp["bags"])], "", compare_markdown(cmp), "",
             "Changes are relative to bag 1, in %.", ""]
    for name, p in plots.items():
        lines += [f"### {name}", "", f"![{name}]({p.name})", ""]
    report = out / "compare.md"
    report.write_text("\n".join(lines))
    return report
