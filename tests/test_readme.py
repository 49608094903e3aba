import re
from pathlib import Path

from experiments.scenario_fields import markdown
from experiments.update_readme import BEGIN, END, PAGES, included, render

ROOT = Path(__file__).parent.parent
README = ROOT / "README.md"


def test_scenario_field_table_matches_the_code():
    text = (ROOT / "docs" / "scenarios.md").read_text()
    table = text[text.index(BEGIN) + len(BEGIN):text.index(END)].strip()
    assert table == markdown(), "regenerate with: .venv/bin/python -m experiments.update_readme"


def test_generated_blocks_match_their_files():
    pages = {page: page.read_text() for page in PAGES}
    for name in ("results.md", "paper_results.md"):
        assert included(pages[ROOT / "docs" / name]), f"docs/{name} includes its generated results tables"
    for page, text in pages.items():
        assert render(text) == text, f"{page.name}: regenerate with: .venv/bin/python -m experiments.update_readme"


def test_readme_is_a_first_page():
    assert len(README.read_bytes()) <= 12 * 1024


def test_relative_links_of_the_docs_resolve():
    broken = []
    for page in PAGES:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text()):
            if not target.startswith(("http://", "https://")) and not (page.parent / target).exists():
                broken.append(f"{page.relative_to(ROOT)}: {target}")
    assert not broken, broken
