"""Rewrite the generated parts of README.md and docs/*.md in place.

    .venv/bin/python -m experiments.update_readme

- the scenario field reference, between ``<!-- scenario-fields:begin -->`` and ``:end``;
- every ``<!-- include:PATH:begin -->`` ... ``<!-- include:PATH:end -->`` block: the
  contents of the results file PATH (relative to the repository), so a generated table
  is never restated by hand.
"""
import re
from pathlib import Path

from experiments.scenario_fields import markdown
from mpf.logio import write_text_atomic

REPO = Path(__file__).resolve().parent.parent
PAGES = (REPO / "README.md", *sorted((REPO / "docs").glob("*.md")))
"""The documentation pages that may hold generated blocks."""
BEGIN, END = "<!-- scenario-fields:begin -->", "<!-- scenario-fields:end -->"
INCLUDE = re.compile(r"(<!-- include:(?P<path>[^ ]+?):begin -->\n)(?P<body>.*?)(<!-- include:(?P=path):end -->)",
                     re.DOTALL)


def included(text: str) -> list[tuple[str, str]]:
    """(path, current body) of each include block of ``text``."""
    return [(m["path"], m["body"]) for m in INCLUDE.finditer(text)]


def render(text: str) -> str:
    """``text`` with the scenario fields (if it has the block) and every include block
    regenerated."""
    if BEGIN in text:
        head, rest = text.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        text = f"{head}{BEGIN}\n{markdown()}\n{END}{tail}"
    return INCLUDE.sub(lambda m: m[1] + (REPO / m["path"]).read_text().strip() + "\n" + m[4], text)


def update() -> None:
    for page in PAGES:
        text = page.read_text()
        rendered = render(text)
        if rendered != text:
            write_text_atomic(page, rendered)


if __name__ == "__main__":
    update()
