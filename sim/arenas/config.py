"""Arena configuration: the arena type, its per-type parameters and the lighting.

Coordinates are world-frame metres (REP-103: x forward, y left, z up); the robot
starts at the origin facing +x in every arena.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from mpf.configio import Uniform

ArenaType = Literal["open", "corridor", "room", "lab_corridor"]


@dataclass(frozen=True)
class Opening:
    """A doorway in a corridor side wall leading into a dead-end side passage."""

    x: float = field(metadata=dict(doc="x of the doorway centre", unit="m"))
    side: Literal["left", "right"] = field(metadata=dict(doc="wall it is in (left = +y)"))
    width: float = field(default=1.2, metadata=dict(doc="doorway (and passage) width", unit="m",
                                                    range=(0.6, 5.0)))
    depth: float = field(default=3.0, metadata=dict(doc="length of the side passage", unit="m",
                                                    range=(0.5, 10.0)))


@dataclass(frozen=True)
class OpenParams:
    """`open`: a square textured floor inside low boundary walls."""

    size: float = field(default=30.0, metadata=dict(doc="side of the square floor inside the walls",
                                                    unit="m", range=(6.0, 100.0)))
    wall_height: float = field(default=0.5, metadata=dict(doc="boundary wall height", unit="m",
                                                          range=(0.1, 3.0)))


DEFAULT_OPENINGS = (Opening(6.0, "left"), Opening(11.0, "right"), Opening(15.5, "left", width=2.5))
DEFAULT_PILLARS = ((4.0, -0.8), (8.5, 0.8), (13.0, -0.8))
"""The corridor's doorways and pillars unless a scene lists its own: laid out for the
default 20 m x 2.5 m corridor."""


@dataclass(frozen=True)
class CorridorParams:
    """`corridor`: a straight corridor along +x with side doorways and pillars."""

    length: float = field(default=20.0, metadata=dict(doc="corridor length along x", unit="m",
                                                      range=(6.0, 60.0)))
    width: float = field(default=2.5, metadata=dict(doc="corridor width (wall to wall)", unit="m",
                                                    range=(1.5, 6.0)))
    start_behind: float = field(default=2.0, metadata=dict(
        doc="distance from the near end wall to the origin", unit="m", range=(0.5, 10.0)))
    openings: tuple[Opening, ...] = field(
        default=DEFAULT_OPENINGS, metadata=dict(doc="side doorways / T-junctions"))
    pillars: tuple[tuple[float, float], ...] = field(
        default=DEFAULT_PILLARS, metadata=dict(doc="pillar centres (x, y)", unit="m"))
    pillar_radius: float = field(default=0.2, metadata=dict(doc="pillar radius", unit="m",
                                                            range=(0.05, 1.0)))

    def __post_init__(self):
        x0, x1 = -self.start_behind, self.length - self.start_behind
        for side in ("left", "right"):
            spans = sorted((o.x - o.width / 2, o.x + o.width / 2) for o in self.openings if o.side == side)
            for lo, hi in spans:
                if lo < x0 + 0.3 or hi > x1 - 0.3:
                    raise ValueError(f"opening [{lo:g}, {hi:g}] m is not inside the corridor "
                                     f"x range [{x0:g}, {x1:g}] m (0.3 m from the ends)"
                                     + self._default_hint("openings", self.openings == DEFAULT_OPENINGS))
            for (_, hi), (lo, _) in zip(spans, spans[1:]):
                if lo < hi + 0.4:
                    raise ValueError(f"{side} openings overlap or are closer than 0.4 m near x = {lo:g} m")
        for px, py in self.pillars:
            if not (x0 < px < x1 and abs(py) + self.pillar_radius < self.width / 2):
                raise ValueError(f"pillar at ({px:g}, {py:g}) m is not inside the corridor"
                                 + self._default_hint("pillars", self.pillars == DEFAULT_PILLARS))

    @staticmethod
    def _default_hint(name: str, is_default: bool) -> str:
        return (f"; it is one of the default {name}, laid out for the default 20 m x 2.5 m corridor: "
                f"set {name}: [] or list your own") if is_default else ""


@dataclass(frozen=True)
class RoomParams:
    """`room`: a furnished room (tables, shelves, a sofa, a partition) with one door."""

    length: float = field(default=8.0, metadata=dict(doc="inner size along x", unit="m",
                                                     range=(7.0, 14.0)))
    width: float = field(default=6.0, metadata=dict(doc="inner size along y", unit="m",
                                                    range=(5.0, 10.0)))
    start_behind: float = field(default=1.5, metadata=dict(
        doc="distance from the back wall to the origin", unit="m", range=(1.0, 3.0)))
    furniture: bool = field(default=True, metadata=dict(doc="place the furniture"))


@dataclass(frozen=True)
class LabCorridorParams:
    """`lab_corridor`: a corridor with an open lab area (desks) on its left and a wide junction."""

    length: float = field(default=20.0, metadata=dict(doc="corridor length along x", unit="m",
                                                      range=(12.0, 60.0)))
    width: float = field(default=2.5, metadata=dict(doc="corridor width", unit="m",
                                                    range=(1.5, 6.0)))
    start_behind: float = field(default=2.0, metadata=dict(
        doc="distance from the near end wall to the origin", unit="m", range=(0.5, 10.0)))
    lab_x: tuple[float, float] = field(default=(3.0, 10.0), metadata=dict(
        doc="x extent of the open lab area on the left", unit="m"))
    lab_depth: float = field(default=5.0, metadata=dict(doc="depth of the lab area beyond the "
                                                        "corridor", unit="m", range=(2.0, 15.0)))
    junction_x: float = field(default=14.0, metadata=dict(doc="x of the cross-junction centre",
                                                          unit="m"))
    junction_width: float = field(default=4.0, metadata=dict(doc="width of the crossing corridor",
                                                             unit="m", range=(1.5, 8.0)))
    junction_depth: float = field(default=4.0, metadata=dict(
        doc="length of each junction arm beyond the corridor", unit="m", range=(1.0, 15.0)))

    def __post_init__(self):
        x0, x1 = -self.start_behind, self.length - self.start_behind
        lo, hi = self.lab_x
        j_lo, j_hi = self.junction_x - self.junction_width / 2, self.junction_x + self.junction_width / 2
        if not x0 + 0.3 <= lo < hi - 2.0:
            raise ValueError(f"lab_x {self.lab_x} must start 0.3 m after the near end ({x0:g} m) "
                             "and be at least 2 m long")
        if not hi + 0.4 <= j_lo or not j_hi <= x1 - 0.3:
            raise ValueError(f"junction [{j_lo:g}, {j_hi:g}] m must lie 0.4 m after the lab area and "
                             f"0.3 m before the far end ({x1:g} m)")


@dataclass(frozen=True)
class LightChange:
    """A timed change of the light intensity: from ``at`` on, the level moves linearly
    over ``ramp`` seconds from its current value to ``scale``."""

    at: float | Uniform = field(metadata=dict(doc="episode time the change starts", unit="s",
                                              range=(0.0, None)))
    scale: float | Uniform = field(metadata=dict(
        doc="light intensity reached, relative to the arena's base lighting", range=(0.0, 3.0)))
    ramp: float | Uniform = field(default=0.0, metadata=dict(
        doc="duration of the linear ramp (0 = a step)", unit="s", range=(0.0, 600.0)))


@dataclass(frozen=True)
class LightingConfig:
    """Ceiling (or sun) lights and ambient light of the arena."""

    intensity: float | Uniform = field(default=1.0, metadata=dict(
        doc="scale on every arena light (diffuse, specular) and the ambient level", range=(0.0, 3.0)))
    ambient: float = field(default=0.35, metadata=dict(doc="uniform ambient light level (grey)",
                                                       range=(0.0, 1.0)))
    diffuse: float = field(default=0.5, metadata=dict(doc="nominal diffuse level of each light",
                                                       range=(0.0, 1.0)))
    shadows: bool = field(default=False, metadata=dict(doc="lights cast shadows (slower rendering)"))
    changes: tuple[LightChange, ...] = field(default=(), metadata=dict(
        doc="timed intensity changes {at: s, scale: factor, ramp: s}, applied in time order"))


@dataclass(frozen=True)
class ArenaConfig:
    """Which arena to build; only the parameter block of the chosen `type` is used."""

    type: ArenaType = field(default="corridor", metadata=dict(doc="arena type"))
    open: OpenParams = field(default_factory=OpenParams)
    corridor: CorridorParams = field(default_factory=CorridorParams)
    room: RoomParams = field(default_factory=RoomParams)
    lab_corridor: LabCorridorParams = field(default_factory=LabCorridorParams)
    lighting: LightingConfig = field(default_factory=LightingConfig)
    texture_seed: int = field(default=0, metadata=dict(
        doc="seed of the procedural texture variation (tile tints, wood grain)", range=(0, None)))
