"""Documentation tables generated from the single sources (params metadata, topic contract).

``python -m hydraulic_loading.docs`` rewrites the marked sections of docs/nodes.md;
test/test_docs.py fails when the documentation drifts from the code.
"""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path

from .contract import topics
from .core.config import PART_TYPES
from .core.params import RunParams, describe

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
GENERATED = ROOT / "docs" / "nodes.md"  # holds the <!-- params --> and <!-- contract --> tables
NODE_PARTS = {
    "bench_simulator": ["plant", "sensors", "valve", "fault"],
    "rbf_observer": ["nominal", "observer"],
    "position_controller": ["nominal", "inner"],
    "impedance_controller": ["outer", "estimator", "spectrum", "safety"],
    "realtime_controller": [*PART_TYPES, "realtime"],
}


# the parameters a user sets to run a test (docs/nodes.md lists them first; the rest are advanced)
ESSENTIAL = (
    "spectrum.kind", "spectrum.level", "spectrum.amplitude", "spectrum.frequency", "spectrum.start_time", "duration",
    "control_period", "outer.damping_mode", "outer.scheduled.approach_speed", "estimator.initial_contact_position",
    "estimator.initial_stiffness", "safety.contact_force_low", "safety.contact_force_high", "safety.position_low",
    "safety.position_high",
)


def _fmt(v: object) -> str:
    if isinstance(v, float):
        return "inf" if math.isinf(v) else f"{v:g}"
    if isinstance(v, tuple):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return str(v)


def _range(row: dict) -> str:
    if row.get("choices"):
        return " \\| ".join(row["choices"])
    lo, hi = row.get("low"), row.get("high")
    return "" if lo is None else f"{_fmt(lo)} … {_fmt(hi)}"


def _table(heading: str, nodes: str, cls: type, prefix: str) -> list[str]:
    rows = [f"**{heading}** ({nodes})\n", "| parameter | default | unit | range | description |\n|---|---|---|---|---|"]
    for row in describe(cls):
        desc = row["description"].replace("|", "\\|")
        rows.append(f"| `{prefix}{row['name']}` | {_fmt(row['default'])} | {row.get('unit') or ''} | {_range(row)} | {desc} |")
    return [*rows, ""]


def params_markdown() -> str:
    from .realtime.loop import LoopParams, ShellParams

    out = []
    for part, cls in [("run", RunParams), *PART_TYPES.items()]:
        nodes = [n for n, parts in NODE_PARTS.items() if part in parts] or ["all nodes"]
        out += _table(part, ", ".join(nodes), cls, "" if part == "run" else part + ".")
    out += _table("realtime", "realtime_controller", LoopParams, "realtime.")
    out += _table("realtime_controller's own", "realtime_controller", ShellParams, "")
    return "\n".join(out).rstrip() + "\n"


def essential_markdown() -> str:
    rows = ["| parameter | default | unit | range | description |", "|---|---|---|---|---|"]
    by_name = {("" if part == "run" else part + ".") + row["name"]: row
               for part, cls in [("run", RunParams), *PART_TYPES.items()] for row in describe(cls)}
    for name in ESSENTIAL:
        row = by_name[name]
        desc = row["description"].replace("|", "\\|")
        rows.append(f"| `{name}` | {_fmt(row['default'])} | {row.get('unit') or ''} | {_range(row)} | {desc} |")
    return "\n".join(rows) + "\n"


def contract_markdown() -> str:
    out = ["| topic | type | publisher | subscribers | QoS | fields (SI units) |", "|---|---|---|---|---|---|"]
    for t in topics():
        fields = "; ".join(f"{k}: {v}" for k, v in t.fields.items()).replace("|", "\\|")
        out.append(f"| `{t.name}` | {t.type} | {t.publisher} | {', '.join(t.subscribers) or '(recorders)'} | {t.qos} | {fields} |")
    return "\n".join(out) + "\n"


def renamed_markdown() -> str:
    from .core.params.checks import RENAMED

    rows = ["| old name | new name | why |", "|---|---|---|"]
    rows += [f"| `{old}` | `{new}` | {why} |" for old, (new, why) in RENAMED.items()]
    return "\n".join(rows) + "\n"


SECTIONS = {"essential": essential_markdown, "params": params_markdown, "contract": contract_markdown,
            "renamed": renamed_markdown}


def render(text: str) -> str:
    for name, fn in SECTIONS.items():
        pattern = re.compile(rf"(<!-- {name}:begin -->\n).*?(<!-- {name}:end -->)", re.S)
        text = pattern.sub(lambda m, fn=fn: m.group(1) + fn() + m.group(2), text)
    return text


def main() -> int:
    GENERATED.write_text(render(GENERATED.read_text()))
    print(f"updated {GENERATED}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
