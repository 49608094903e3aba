"""Print the scenario-file field reference (markdown) that README.md includes.

    .venv/bin/python experiments/scenario_fields.py
"""
from sim.scenario import scenario_fields


def markdown() -> str:
    lines = ["| field | type | default | meaning [unit] |", "|---|---|---|---|"]
    for name, kind, default, doc in scenario_fields():
        cell = lambda text: str(text).replace("|", "\\|")
        lines.append(f"| `{name}` | {cell(kind)} | {cell(default)} | {cell(doc)} |")
    return "\n".join(lines)


if __name__ == "__main__":
    print(markdown())
