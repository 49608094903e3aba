"""Scenario files: YAML in sim/scenes/ (or any path) validated into a frozen Scenario.

A scenario is an arena, the robot and its camera, the people with their scripted
motion, and which person the robot follows. Every error is one line naming the file,
the field, the bad value and what is allowed.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from mpf.configio import ConfigError, load, read_yaml, resolve
from sim.arenas import ArenaConfig, ArenaLayout
from sim.arenas.layout import OUTSIDE
from sim.camera import CameraConfig
from sim.detector import DetectorNoise
from sim.faults import FaultsConfig, cut_in_fields, cut_in_person
from sim.humans import PersonConfig
from sim.humans.config import StartPose, Step, WalkTo
from sim.humans.motion import CORNER_CUT, corner_arc, corner_into
from sim.robot import RobotConfig

SCENES_DIR = Path(__file__).parent / "scenes"
PERSON_CLEARANCE = 0.25
"""Margin (m) kept between a person's path and any obstacle (about a body radius)."""


@dataclass(frozen=True)
class FollowSpec:
    """Whom the robot follows and how closely."""

    target: str = field(metadata=dict(doc="name of the person to follow"))
    distance: float = field(default=1.5, metadata=dict(
        doc="following distance the controller keeps", unit="m", range=(0.3, 5.0)))
    start_after: float = field(default=0.0, metadata=dict(
        doc="the robot holds still (zero command) until this time", unit="s", range=(0.0, 3600.0)))


@dataclass(frozen=True)
class PhysicsConfig:
    """Simulation rates."""

    timestep: float = field(default=0.002, metadata=dict(
        doc="physics step", unit="s", range=(0.0005, 0.005)))


@dataclass(frozen=True)
class Scenario:
    """One scenario file."""

    follow: FollowSpec
    people: tuple[PersonConfig, ...] = field(metadata=dict(doc="the people, target included"))
    description: str = field(default="", metadata=dict(doc="what the scenario stresses"))
    duration: float = field(default=30.0, metadata=dict(
        doc="episode length", unit="s", range=(0.1, 3600.0)))
    arena: ArenaConfig = field(default_factory=ArenaConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    detector: DetectorNoise = field(default_factory=DetectorNoise, metadata=dict(
        doc="errors of the simulated person detector (segmentation oracle)"))
    physics: PhysicsConfig = field(default_factory=PhysicsConfig)
    faults: FaultsConfig = field(default_factory=FaultsConfig, metadata=dict(
        doc="injected faults (sim/faults.py); the others are camera, detector and lighting options"))


def builtin_names() -> list[str]:
    """Names of the scenarios shipped in sim/scenes/."""
    return sorted(p.stem for p in SCENES_DIR.glob("*.yaml"))


def scenario_path(name_or_path: str) -> Path:
    """A built-in name or a YAML path -> the file; unknown names list the built-ins."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or path.exists():
        return path
    candidate = SCENES_DIR / f"{name_or_path}.yaml"
    if candidate.exists():
        return candidate
    raise ConfigError("scenario", "", f"unknown scenario {name_or_path!r}; built-in: "
                      + ", ".join(builtin_names()))


def load_scenario(name_or_path: str, overlay: dict | None = None, overlay_name: str = "overlay"
                  ) -> tuple[Scenario, str]:
    """Parse and validate a scenario; returns it and the source name used in errors.

    ``overlay`` (a partial scenario mapping, e.g. a fault of the regression suites) is
    merged in first: mappings recursively, any other value replaced; errors then name
    ``<file> + <overlay_name>``. A ``faults.cut_in`` adds her as one more person.
    """
    path = scenario_path(name_or_path)
    source = str(path) if path.parent != SCENES_DIR else path.name
    data = read_yaml(path)
    if not isinstance(data, dict):
        raise ConfigError(source, "", f"expected a mapping at the top level, got {type(data).__name__}")
    if overlay:
        data, source = merge(data, overlay), f"{source} + {overlay_name}"
    scenario = load(Scenario, data, source)
    cut = scenario.faults.cut_in
    if cut is not None:
        if cut.name in [p.name for p in scenario.people]:
            raise ConfigError(source, "faults.cut_in.name", f"{cut.name!r} is already a person; pick an unused name")
        scenario = replace(scenario, people=scenario.people + (cut_in_person(cut, scenario.follow.target),))
    _check_references(scenario, source)
    return scenario, source


def merge(base: dict, overlay: dict) -> dict:
    """``base`` with ``overlay`` merged in: nested mappings merge, other values replace."""
    out = dict(base)
    for key, value in overlay.items():
        out[key] = merge(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def resolve_scenario(scenario: Scenario, seed: int) -> Scenario:
    """Draw every declared random value (``{uniform: [lo, hi]}`` fields) with ``seed``."""
    return resolve(scenario, np.random.default_rng([seed, 0x5CE]))


def _check_references(s: Scenario, source: str) -> None:
    names = [p.name for p in s.people]
    for i, name in enumerate(names):
        if name in names[:i]:
            raise ConfigError(source, f"people[{i}].name", f"{name!r} is used twice; names must be unique")
    if s.follow.target not in names:
        raise ConfigError(source, "follow.target", f"{s.follow.target!r} is not a person; "
                          f"people: {', '.join(names) or '(none)'}")
    for i, person in enumerate(s.people):
        if person.like is None:
            continue
        if person.like not in names:
            raise ConfigError(source, f"people[{i}].like", f"{person.like!r} is not a person; "
                              f"people: {', '.join(names)}")
        seen, cursor = {person.name}, person
        while cursor.like is not None:
            if cursor.like in seen:
                raise ConfigError(source, f"people[{i}].like",
                                  f"{person.like!r} makes a cycle of look-alikes")
            seen.add(cursor.like)
            cursor = s.people[names.index(cursor.like)]


def _inside(hit: str, margin: float) -> str:
    """How a point that ``contains_obstacle`` flagged with ``hit`` is placed."""
    if hit == OUTSIDE:
        return f"is off the arena's floor (beyond its walls or within {margin:g} m of them)"
    return f"is inside {hit} (or within {margin:g} m of it)"


def _field(s: Scenario, person: int, step: int | None = None) -> str:
    """The scenario field a person's start (``step`` None) or path step ``step`` comes
    from: ``people[i]...``, or ``faults.cut_in...`` for the person a cut-in adds (the last)."""
    if s.faults.cut_in is None or person < len(s.people) - 1:
        return f"people[{person}].start" if step is None else f"people[{person}].path[{step}].to"
    return "faults.cut_in.start" if step is None else cut_in_fields(s.faults.cut_in)[step]


def check_geometry(s: Scenario, layout: ArenaLayout, source: str) -> None:
    """Start poses and waypoints of a resolved scenario must be clear of obstacles."""
    start = np.array([s.robot.start.x, s.robot.start.y])
    hit = layout.contains_obstacle(start, 0.3)
    if hit:
        raise ConfigError(source, "robot.start", f"({start[0]:.2f}, {start[1]:.2f}) {_inside(hit, 0.3)}")
    for i, person in enumerate(s.people):
        here = np.array([person.start.x, person.start.y])
        hit = layout.contains_obstacle(here, PERSON_CLEARANCE)
        if hit:
            raise ConfigError(source, _field(s, i),
                              f"({here[0]:.2f}, {here[1]:.2f}) {_inside(hit, PERSON_CLEARANCE)}")
        for j, step in enumerate(person.path):
            if not hasattr(step, "to"):
                continue
            there = np.array(step.to)
            where = _field(s, i, j)
            hit = layout.contains_obstacle(there, PERSON_CLEARANCE)
            if hit:
                raise ConfigError(source, where, f"[{there[0]:.2f}, {there[1]:.2f}] {_inside(hit, PERSON_CLEARANCE)}")
            hit = layout.segment_blocked(here, there, PERSON_CLEARANCE)
            if hit:
                through = "leaves the arena's floor" if hit == OUTSIDE else f"goes through {hit}"
                raise ConfigError(source, where, f"the walk from ({here[0]:.2f}, {here[1]:.2f}) to "
                                  f"[{there[0]:.2f}, {there[1]:.2f}] {through}")
            here = there


Point = tuple[float, float]
CUT_HALVINGS = 8
"""Bisection steps for the cut of a corner whose rounding at CORNER_CUT is blocked."""


def corner_cuts(s: Scenario, layout: ArenaLayout) -> tuple[tuple[float, ...], ...]:
    """Per person and path step of a checked scenario, how far (m) her rounded path may pass
    from that step's waypoint (``MotionModel``'s ``corner_cuts``): CORNER_CUT, or where the
    rounding at her walking speed would come within PERSON_CLEARANCE of an obstacle (a door
    jamb inside the corner), the largest cut that keeps clear of it (0: she stops on the
    waypoint and turns there)."""
    return tuple(_person_corner_cuts(person, layout) for person in s.people)


def _person_corner_cuts(person: PersonConfig, layout: ArenaLayout) -> tuple[float, ...]:
    fastest = person.speed_scale * max([1.0] + [e.speed_scale for e in person.events
                                                if hasattr(e, "speed_scale")])
    cuts = []
    for corner in tight_corners(person.start, person.path, person.loop, layout):
        if corner is None:
            cuts.append(CORNER_CUT)
        else:
            *legs, speed = corner
            cuts.append(arc_cut(*legs, speed * fastest, layout))
    return tuple(cuts)


@functools.lru_cache(maxsize=1024)
def tight_corners(start: StartPose, path: tuple[Step, ...], loop: bool, layout: ArenaLayout
                  ) -> tuple[tuple[Point, Point, Point, float] | None, ...]:
    """Per step of a person's path, None where her rounding keeps clear of every obstacle at
    any speed (``_open_corner``), else the corner (the leg's start, the waypoint, the next
    waypoint, m; the step's speed, m/s) for ``arc_cut``. Free of speeds, so episodes with
    new random walking speeds reuse it."""
    corners: list[tuple[Point, Point, Point, float] | None] = []
    here = np.array([start.x, start.y])
    for step, into in zip(path, corner_into(path, loop)):
        following = None if into is None else path[into]
        corner = None
        if isinstance(step, WalkTo) and isinstance(following, WalkTo):  # not into an approach: its end moves
            there, after = np.array(step.to), np.array(following.to)
            if not _open_corner(here, there, after, layout):
                corner = (tuple(here), tuple(there), tuple(after), float(step.speed))
        corners.append(corner)
        if isinstance(step, WalkTo):
            here = np.array(step.to)
    return tuple(corners)


def _open_corner(here: np.ndarray, there: np.ndarray, after: np.ndarray, layout: ArenaLayout) -> bool:
    """Whether the corner at ``there`` is rounded at CORNER_CUT at any walking speed: the
    widest rounding (``corner_arc`` at any speed) leaves the first leg and rejoins the
    second at two points, and at any speed the rounded path, and the chords ``arc_cut``
    walks, lie in the triangle of those two points and the waypoint; a triangle on one
    floor region whose sides keep PERSON_CLEARANCE from every obstacle, with no obstacle
    inside it, keeps it from all of them."""
    widest = corner_arc(here, there, after, math.inf)
    if len(widest) == 1:
        return True  # straight on or a U-turn: she passes or stops on the waypoint
    corners = (widest[0], there, widest[-1])
    sides = zip(corners, corners[1:] + corners[:1])
    return (all(layout.segment_blocked(a, b, PERSON_CLEARANCE) is None for a, b in sides)
            and not any(_in_triangle(np.array([ob.cx, ob.cy]), *corners) for ob in layout.obstacles)
            and any(all(r.contains(p) for p in corners) for r in layout.regions))


def _in_triangle(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> bool:
    """Whether point ``p`` lies in the triangle a b c (all (2,), m), its sides included."""
    def cross(u: np.ndarray, v: np.ndarray, w: np.ndarray) -> float:
        return float((v[0] - u[0]) * (w[1] - u[1]) - (v[1] - u[1]) * (w[0] - u[0]))
    turns = (cross(a, b, p), cross(b, c, p), cross(c, a, p))
    return min(turns) >= 0.0 or max(turns) <= 0.0


def arc_cut(here: Point, there: Point, after: Point, speed: float, layout: ArenaLayout) -> float:
    """The cut (m) of the corner at ``there`` between the legs from ``here`` and on to
    ``after``, walked at ``speed`` (m/s): CORNER_CUT, or the largest cut whose rounded path
    keeps PERSON_CLEARANCE from every obstacle (bisected, CUT_HALVINGS steps)."""
    here, there, after = np.array(here), np.array(there), np.array(after)

    def clear(cut: float) -> bool:
        arc = corner_arc(here, there, after, speed, cut)
        reach = float(np.max(np.hypot(*(arc - there).T)))  # the arc lies within reach of the corner
        local = layout.near(there, PERSON_CLEARANCE + reach)
        return not any(local.segment_blocked(a, b, PERSON_CLEARANCE) for a, b in zip(arc[:-1], arc[1:]))
    if clear(CORNER_CUT):
        return CORNER_CUT
    lo, hi = 0.0, CORNER_CUT
    for _ in range(CUT_HALVINGS):
        lo, hi = ((lo + hi) / 2, hi) if clear((lo + hi) / 2) else (lo, (lo + hi) / 2)
    return lo


def scenario_fields() -> list[tuple[str, str, str, str]]:
    """README rows for every scenario field."""
    from mpf.configio import field_docs
    return field_docs(Scenario)


