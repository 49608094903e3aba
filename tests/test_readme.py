from pathlib import Path

from experiments.scenario_fields import markdown

README = Path(__file__).parent.parent / "README.md"


def test_readme_scenario_field_table_matches_the_code():
    text = README.read_text()
    begin, end = "<!-- scenario-fields:begin -->", "<!-- scenario-fields:end -->"
    table = text[text.index(begin) + len(begin):text.index(end)].strip()
    assert table == markdown(), "regenerate with: .venv/bin/python -m experiments.update_readme"


def test_readme_generated_blocks_match_their_files():
    from experiments.update_readme import included, render

    text = README.read_text()
    assert included(text), "the README includes its generated results tables"
    assert render(text) == text, "regenerate with: .venv/bin/python -m experiments.update_readme"
