"""Small scenario files for tests, written as YAML like a user would."""
from __future__ import annotations

from pathlib import Path

import yaml


def person(name: str, x: float, y: float, yaw: float = 0.0, **extra) -> dict:
    return {"name": name, "start": {"x": x, "y": y, "yaw": yaw}, **extra}


def scenario(people: list[dict], target: str | None = None, **extra) -> dict:
    data = {"duration": 3.0, "arena": {"type": "open"},
            "follow": {"target": target or people[0]["name"]}, "people": people}
    data.update(extra)
    return data


def write(tmp_path: Path, data: dict, name: str = "scene.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path
