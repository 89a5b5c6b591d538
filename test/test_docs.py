"""The documentation's parameter and topic tables are generated from the code: they must not drift; the
front page links only to documents that exist."""

import re

import pytest

from hydraulic_loading.docs import GENERATED, README, ROOT, render


def test_generated_tables_match_the_code():
    text = GENERATED.read_text()
    assert "<!-- params:begin -->" in text and "<!-- contract:begin -->" in text
    assert render(text) == text, "docs/nodes.md is stale: run `python -m hydraulic_loading.docs`"


def test_links_resolve_and_the_front_page_is_short():
    front = README.read_text()
    assert len(front.splitlines()) <= 250
    for doc in (README, *sorted((ROOT / "docs").glob("*.md"))):
        for target in re.findall(r"\]\(([^)#]+)\)", doc.read_text()):
            if not target.startswith("http"):
                assert (doc.parent / target).exists(), (doc.name, target)


@pytest.mark.slow
def test_front_page_offline_examples_run_as_written(tmp_path):
    """The README's simulate, analyze and freqresp lines, word for word (graph and paper lines run in the demo)."""
    import shlex
    import subprocess
    import sys

    block = README.read_text().split("```bash\nhydraulic-loading simulate", 1)[1].split("```", 1)[0]
    lines = ["hydraulic-loading simulate" + block.splitlines()[0], *block.splitlines()[1:]]
    for line in lines:
        argv = shlex.split(line.split("#", 1)[0])
        if argv and argv[1] in ("simulate", "analyze", "freqresp"):
            p = subprocess.run([sys.executable, "-m", "hydraulic_loading", *argv[1:]], cwd=tmp_path,
                               capture_output=True, text=True, timeout=300)
            assert p.returncode == 0, (line, p.stderr[-1000:])
    assert (tmp_path / "out" / "cf" / "bag_report" / "report.md").is_file()
