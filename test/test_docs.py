"""The documentation's parameter and topic tables are generated from the code: they must not drift; the
front page links only to documents that exist."""

import re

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
