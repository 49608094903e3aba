"""Rewrite the generated tables of README.md in place (the scenario field reference).

    .venv/bin/python experiments/update_readme.py
"""
from pathlib import Path

from experiments.scenario_fields import markdown
from mpf.logio import write_text_atomic

README = Path(__file__).resolve().parent.parent / "README.md"
BEGIN, END = "<!-- scenario-fields:begin -->", "<!-- scenario-fields:end -->"


def update() -> None:
    text = README.read_text()
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    write_text_atomic(README, f"{head}{BEGIN}\n{markdown()}\n{END}{tail}")


if __name__ == "__main__":
    update()
