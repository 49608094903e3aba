"""Measure, from oracle (or pipeline) runs, the attributes each scene claims to have.

    .venv/bin/mpf run corridor1 --controller oracle --out runs/scenes/corridor1 --quiet
    .venv/bin/python -m experiments.scene_report runs/scenes/*

Reads metrics.json and groundtruth.csv of each run folder and prints one markdown row
per run: occlusions of the target (runs of frames whose visible fraction is below
``--hidden``; long when they last at least ``--long`` s), crossings (episodes in which
another person's visible box overlaps the target's; "in front" when that person is the
nearer one to the robot), the range of the robot-target distance, the strongest
look-alike similarity, the light level range and the clothes events, with the run's
collisions, obstacle contacts and following rate.
"""
from __future__ import annotations

import argparse
import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sim.arenas import light_scale_at
from sim.humans.config import JacketEvent
from sim.scenario import Scenario, load_scenario, resolve_scenario

HIDDEN = 0.15
"""Visible fraction below which the target counts as hidden (the detector's default
``min_visible_fraction``)."""
LONG = 1.0
"""An occlusion at least this long (s) is long-term."""
MERGE_GAP = 0.5
"""Overlap episodes of one person separated by less than this (s) count as one crossing."""


@dataclass(frozen=True)
class Attributes:
    """What one run shows."""

    long_occlusions: int
    longest_occlusion_s: float
    short_occlusions: int
    crossings: int
    crossings_in_front: int
    distance_range_m: tuple[float, float]


def _column(rows: list[dict], key: str) -> np.ndarray:
    return np.array([float(r[key]) if r[key] != "" else np.nan for r in rows])


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, end) index pairs of the runs of True in a 1-D bool array."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


def _boxes(rows: list[dict], name: str) -> np.ndarray:
    """(T, 4) visible boxes [u_tl, v_tl, u_br, v_br] (px), NaN where not visible."""
    return np.stack([_column(rows, f"{name}.{k}") for k in ("u_tl", "v_tl", "u_br", "v_br")], axis=1)


def measure(rows: list[dict], target: str, others: list[str], fps: float,
            hidden: float = HIDDEN, long: float = LONG) -> Attributes:
    """Attributes of one groundtruth.csv (``rows`` as read by csv.DictReader)."""
    dt = 1.0 / fps
    visible = np.nan_to_num(_column(rows, f"{target}.visible_fraction"), nan=0.0)
    spans = [(end - start) * dt for start, end in _runs(visible < hidden)]
    robot = np.stack([_column(rows, "robot_x"), _column(rows, "robot_y")], axis=1)
    def distance(name: str) -> np.ndarray:
        return np.hypot(*(np.stack([_column(rows, f"{name}.x"), _column(rows, f"{name}.y")], 1) - robot).T)
    target_distance = distance(target)
    mine = _boxes(rows, target)
    crossings = in_front = 0
    gap = max(1, int(round(MERGE_GAP / dt)))
    for other in others:
        theirs = _boxes(rows, other)
        overlap = ((np.minimum(mine[:, 2], theirs[:, 2]) > np.maximum(mine[:, 0], theirs[:, 0]))
                   & (np.minimum(mine[:, 3], theirs[:, 3]) > np.maximum(mine[:, 1], theirs[:, 1])))
        episodes = []
        for start, end in _runs(overlap):
            if episodes and start - episodes[-1][1] < gap:
                episodes[-1] = (episodes[-1][0], end)
            else:
                episodes.append((start, end))
        nearer = distance(other) < target_distance
        crossings += len(episodes)
        in_front += sum(bool(nearer[start:end].any()) for start, end in episodes)
    return Attributes(sum(s >= long for s in spans), max(spans, default=0.0),
                      sum(s < long for s in spans), crossings, in_front,
                      (float(np.nanmin(target_distance)), float(np.nanmax(target_distance))))


def _similarity(scenario: Scenario) -> float:
    """Strongest look-alike similarity of anyone to the target (along `like` chains)."""
    by_name = {p.name: p for p in scenario.people}
    best = 0.0
    for person in scenario.people:
        similarity, cursor = 1.0, person
        while cursor.like is not None and cursor.name != scenario.follow.target:
            similarity *= float(cursor.similarity)
            cursor = by_name[cursor.like]
        if cursor.name == scenario.follow.target and person.name != cursor.name:
            best = max(best, similarity)
    return best


def _extras(scenario: Scenario, seconds: float) -> str:
    """Light level range (when it changes) and the target's jacket events."""
    notes = []
    changes = scenario.arena.lighting.changes
    if changes:
        levels = [light_scale_at(changes, t) for t in np.arange(0.0, seconds, 0.1)]
        notes.append(f"light {min(levels):.2f}-{max(levels):.2f}")
    target = next(p for p in scenario.people if p.name == scenario.follow.target)
    for event in target.events:
        if isinstance(event, JacketEvent):
            notes.append(f"jacket {'on' if event.jacket else 'off'} {float(event.at):.1f} s")
    return ", ".join(notes)


def report_row(run: Path, hidden: float = HIDDEN, long: float = LONG) -> str:
    """One markdown table row for a run folder."""
    metrics = json.loads((run / "metrics.json").read_text())
    scenario = resolve_scenario(load_scenario(metrics["source"] if Path(metrics["source"]).exists()
                                              else metrics["scenario"])[0], metrics["seed"])
    with (run / "groundtruth.csv").open() as f:
        rows = list(csv.DictReader(f))
    target = scenario.follow.target
    others = [p.name for p in scenario.people if p.name != target]
    a = measure(rows, target, others, scenario.camera.fps, hidden, long)
    lo, hi = a.distance_range_m
    cells = [metrics["scenario"], scenario.arena.type, str(len(scenario.people)),
             f"{_similarity(scenario):.1f}", str(a.long_occlusions), f"{a.longest_occlusion_s:.1f}",
             str(a.short_occlusions), f"{a.crossings} ({a.crossings_in_front})",
             f"{lo:.1f}-{hi:.1f}", _extras(scenario, metrics["sim_seconds"]) or "-",
             str(metrics["collisions"]), str(metrics["obstacle_contacts"]),
             f"{metrics['following_rate']:.2f}"]
    return "| " + " | ".join(cells) + " |"


HEADER = ("| scene | arena | people | similarity | long occl. | longest (s) | short occl. | "
          "crossings (in front) | distance (m) | other | collisions | obstacle contacts | "
          "following rate |\n|" + "---|" * 13)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=Path, help="run folders (metrics.json, groundtruth.csv)")
    parser.add_argument("--hidden", type=float, default=HIDDEN,
                        help=f"visible fraction below which the target is hidden (default {HIDDEN})")
    parser.add_argument("--long", type=float, default=LONG,
                        help=f"shortest long-term occlusion, s (default {LONG})")
    args = parser.parse_args()
    print(HEADER)
    for run in args.runs:
        print(report_row(run, args.hidden, args.long))


if __name__ == "__main__":
    main()
