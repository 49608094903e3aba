"""Renderer-independent arena plans: solids with materials, walkable regions, lights,
and the wall-building helpers the floor plans share. World-frame metres."""
from __future__ import annotations

from dataclasses import dataclass

from sim.arenas.config import Opening
from sim.arenas.layout import Circle, Rect, Region

WALL_THICKNESS = 0.2
"""Thickness of every wall (m)."""


@dataclass(frozen=True)
class Solid:
    """An obstacle standing on the floor: its footprint (with top height) and material."""

    shape: Rect | Circle
    material: str


@dataclass(frozen=True)
class LightPlacement:
    """A light: name, position (m), direction (unit), its diffuse level relative to the
    configured one, and whether it may cast shadows."""

    name: str
    pos: tuple[float, float, float]
    directional: bool = False
    dir: tuple[float, float, float] = (0.0, 0.0, -1.0)
    level: float = 1.0
    shadows: bool = True


@dataclass(frozen=True)
class Plan:
    """Everything needed to build one arena.

    ceiling : ceiling height (m), or None for an open sky.
    """

    arena_type: str
    solids: tuple[Solid, ...]
    regions: tuple[Region, ...]
    floor_material: str
    ceiling: float | None
    lights: tuple[LightPlacement, ...]


def _spans(lo: float, hi: float, gaps: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """[lo, hi] minus the `gaps` intervals, dropping slivers under 1 cm."""
    out, start = [], lo
    for g0, g1 in sorted(gaps):
        if g0 > start:
            out.append((start, min(g0, hi)))
        start = max(start, g1)
    if start < hi:
        out.append((start, hi))
    return [(a, b) for a, b in out if b - a > 0.01]


def wall_x(name: str, y_face: float, x0: float, x1: float, outward: int, height: float,
           material: str, gaps: list[tuple[float, float]] = ()) -> list[Solid]:
    """Wall parallel to x whose inner face is at y = `y_face` and whose body lies on the
    `outward` (+1 / -1) side, spanning [x0, x1] plus one thickness at each end (closing the
    corners), minus the doorway `gaps` (x intervals)."""
    t = WALL_THICKNESS
    cy = y_face + outward * t / 2
    return [Solid(Rect(f"{name}_{i}", (a + b) / 2, cy, (b - a) / 2, t / 2, 0.0, height), material)
            for i, (a, b) in enumerate(_spans(x0 - t, x1 + t, list(gaps)))]


def wall_y(name: str, x_face: float, y0: float, y1: float, outward: int, height: float,
           material: str) -> list[Solid]:
    """Wall parallel to y with inner face at x = `x_face`, spanning [y0, y1] exactly."""
    t = WALL_THICKNESS
    return [Solid(Rect(name, x_face + outward * t / 2, (y0 + y1) / 2, t / 2, (y1 - y0) / 2,
                       0.0, height), material)]


def hall(name: str, x0: float, x1: float, half_width: float, openings: tuple[Opening, ...],
         height: float, material: str) -> tuple[list[Solid], list[Region]]:
    """A closed hall x in [x0, x1], |y| <= half_width whose side walls have the `openings`,
    each leading into a dead-end side passage of the opening's width and depth."""
    hw = half_width
    solids = wall_y(f"{name}_end_near", x0, -hw, hw, -1, height, material)
    solids += wall_y(f"{name}_end_far", x1, -hw, hw, +1, height, material)
    regions = [Region(x0, -hw, x1, hw)]
    for side, sign in (("left", 1), ("right", -1)):
        own = [o for o in openings if o.side == side]
        gaps = [(o.x - o.width / 2, o.x + o.width / 2) for o in own]
        solids += wall_x(f"{name}_{side}", sign * hw, x0, x1, sign, height, material, gaps)
        for i, o in enumerate(own):
            lo, hi = o.x - o.width / 2, o.x + o.width / 2
            y_in, y_out = sign * hw, sign * (hw + o.depth)
            tag = f"{name}_{side}_passage{i}"
            solids += wall_y(f"{tag}_wall_a", lo, min(y_in, y_out), max(y_in, y_out), -1, height, material)
            solids += wall_y(f"{tag}_wall_b", hi, min(y_in, y_out), max(y_in, y_out), +1, height, material)
            solids += wall_x(f"{tag}_end", y_out, lo, hi, sign, height, material)
            regions.append(Region(lo, min(y_in, y_out), hi, max(y_in, y_out)))
    return solids, regions


BOUNCE_LEVEL = 0.4
"""Level of the upward light that stands in for light bounced onto the ceiling."""


def ceiling_lights(points: list[tuple[float, float]], height: float) -> tuple[LightPlacement, ...]:
    """Downward ceiling lights 5 cm below a ceiling at `height` (m) over the (x, y) points,
    plus one shadowless upward directional light so the ceiling is not left in the dark."""
    spots = [LightPlacement(f"arena/light_{i}", (x, y, height - 0.05)) for i, (x, y) in enumerate(points)]
    bounce = LightPlacement("arena/light_bounce", (0.0, 0.0, 0.0), directional=True,
                            dir=(0.0, 0.0, 1.0), level=BOUNCE_LEVEL, shadows=False)
    return tuple(spots) + (bounce,)
