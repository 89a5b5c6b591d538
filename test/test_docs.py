"""The README's parameter and topic tables are generated from the code: they must not drift."""

from hydraulic_loading.docs import README, render


def test_readme_tables_match_the_code():
    text = README.read_text()
    assert "<!-- params:begin -->" in text and "<!-- contract:begin -->" in text
    assert render(text) == text, "README is stale: run `python -m hydraulic_loading.docs`"
