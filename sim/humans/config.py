"""Scenario-file configuration of one simulated person: body, look, scripted motion.

Loaded with ``mpf.configio.load(PersonConfig, mapping, source)``. Random-capable fields
(``float | Uniform``) are resolved by the scenario loader with ``mpf.configio.resolve``
before the runtime sees them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, Union

import numpy as np

from mpf.configio import Uniform

PALETTE: dict[str, tuple[float, float, float]] = {
    "black": (0.05, 0.05, 0.05),
    "white": (0.92, 0.92, 0.90),
    "grey": (0.50, 0.50, 0.50),
    "dark_grey": (0.22, 0.22, 0.24),
    "red": (0.75, 0.10, 0.10),
    "orange": (0.90, 0.45, 0.10),
    "yellow": (0.92, 0.80, 0.15),
    "green": (0.15, 0.55, 0.20),
    "olive": (0.40, 0.42, 0.15),
    "teal": (0.05, 0.50, 0.50),
    "blue": (0.12, 0.30, 0.75),
    "light_blue": (0.50, 0.70, 0.90),
    "navy": (0.08, 0.10, 0.30),
    "purple": (0.45, 0.18, 0.55),
    "pink": (0.90, 0.55, 0.65),
    "brown": (0.40, 0.25, 0.12),
    "beige": (0.80, 0.72, 0.55),
    "denim": (0.20, 0.30, 0.48),
    "skin_light": (0.93, 0.76, 0.64),
    "skin_medium": (0.78, 0.57, 0.42),
    "skin_dark": (0.42, 0.27, 0.18),
    "hair_black": (0.06, 0.05, 0.05),
    "hair_brown": (0.30, 0.18, 0.09),
    "hair_blond": (0.80, 0.66, 0.38),
    "hair_grey": (0.65, 0.65, 0.65),
}
"""Named colours (linear RGB in 0..1) a scenario may use instead of [r, g, b]."""

CLOTH_COLOURS = tuple(n for n in PALETTE if not n.startswith(("skin_", "hair_")))
SKIN_COLOURS = tuple(n for n in PALETTE if n.startswith("skin_"))
HAIR_COLOURS = tuple(n for n in PALETTE if n.startswith("hair_"))

Colour = Union[str, tuple[float, float, float]]
"""A palette name or [r, g, b] in 0..1."""

TopPattern = Literal["plain", "stripes", "checks", "logo"]
HairStyle = Literal["short", "long", "none"]


def rgb(colour: Colour) -> np.ndarray:
    """(3,) float RGB in 0..1 of a palette name or an [r, g, b] triple."""
    if isinstance(colour, str):
        if colour not in PALETTE:
            raise ValueError(f"unknown colour {colour!r}; allowed: {', '.join(PALETTE)} "
                             "or [r, g, b] in 0..1")
        return np.array(PALETTE[colour])
    value = np.asarray(colour, dtype=float)
    if value.shape != (3,) or np.any(value < 0) or np.any(value > 1):
        raise ValueError(f"colour {colour!r} must be [r, g, b] with each in 0..1")
    return value


def _colour(doc: str, default: Colour | None):
    return field(default=default, metadata=dict(doc=doc, range=(0.0, 1.0)))


@dataclass(frozen=True)
class Appearance:
    """Clothes and looks; every colour is a palette name or [r, g, b] in 0..1."""

    top: Colour = _colour("shirt colour (torso, short sleeves)", "blue")
    top_pattern: TopPattern = field(default="plain", metadata=dict(
        doc="shirt pattern: plain, horizontal stripes, checks, or a chest logo"))
    pattern_colour: Colour = _colour("second colour of the shirt pattern", "white")
    bottom: Colour = _colour("trousers colour (hips and legs)", "denim")
    shoes: Colour = _colour("shoe colour", "black")
    skin: Colour = _colour("skin colour (face, forearms, hands)", "skin_medium")
    hair: HairStyle = field(default="short", metadata=dict(doc="hair style (mesh figure)"))
    hair_colour: Colour = _colour("hair colour", "hair_brown")
    jacket: Colour | None = _colour("jacket colour; null = the person has no jacket", None)
    jacket_on: bool = field(default=True, metadata=dict(
        doc="whether the jacket is worn at t = 0 (jacket events change it)"))
    bag: Colour | None = _colour("backpack colour (mesh figure); null = no bag", None)

    def __post_init__(self):
        for name in ("top", "pattern_colour", "bottom", "shoes", "skin", "hair_colour",
                     "jacket", "bag"):
            value = getattr(self, name)
            if value is not None:
                try:
                    rgb(value)
                except ValueError as exc:
                    raise ValueError(f"{name}: {exc}") from None


@dataclass(frozen=True)
class StartPose:
    """Initial planar pose in the world frame."""

    x: float | Uniform = field(default=0.0, metadata=dict(doc="start x", unit="m"))
    y: float | Uniform = field(default=0.0, metadata=dict(doc="start y", unit="m"))
    yaw: float | Uniform = field(default=0.0, metadata=dict(
        doc="start heading", unit="rad", range=(-2 * math.pi, 2 * math.pi)))


SPEED_RANGE = (0.05, 3.0)


@dataclass(frozen=True)
class WalkTo:
    """Walk to a waypoint at a cruising speed (rounding it as a corner if the next step walks too)."""

    to: tuple[float, float] = field(metadata=dict(doc="waypoint [x, y] in the world", unit="m"))
    speed: float = field(default=1.2, metadata=dict(doc="cruising speed", unit="m/s",
                                                    range=SPEED_RANGE))


@dataclass(frozen=True)
class Wait:
    """Stand still for a while."""

    wait: float | Uniform = field(metadata=dict(doc="duration", unit="s", range=(0.0, None)))


@dataclass(frozen=True)
class Turn:
    """Turn in place to an absolute heading (at the yaw-rate limit)."""

    turn: float = field(metadata=dict(doc="heading to face", unit="rad",
                                      range=(-2 * math.pi, 2 * math.pi)))


@dataclass(frozen=True)
class ApproachRobot:
    """Walk toward the robot's current position until this close to it, then stop."""

    approach_robot: float = field(metadata=dict(
        doc="stop distance from the robot centre", unit="m", range=(0.5, None)))
    speed: float = field(default=1.0, metadata=dict(doc="cruising speed", unit="m/s",
                                                    range=SPEED_RANGE))


Step = Union[WalkTo, Wait, Turn, ApproachRobot]
"""One path step, told apart by its keys (to / wait / turn / approach_robot)."""


@dataclass(frozen=True)
class JacketEvent:
    """Put the jacket on (true) or take it off (false) at a time."""

    at: float | Uniform = field(metadata=dict(doc="episode time", unit="s", range=(0.0, None)))
    jacket: bool = field(metadata=dict(doc="true = wear the jacket, false = take it off"))


@dataclass(frozen=True)
class SpeedEvent:
    """From a time on, multiply all path speeds by a factor (on top of speed_scale)."""

    at: float | Uniform = field(metadata=dict(doc="episode time", unit="s", range=(0.0, None)))
    speed_scale: float | Uniform = field(metadata=dict(
        doc="speed factor from then on", range=(0.1, 3.0)))


Event = Union[JacketEvent, SpeedEvent]


@dataclass(frozen=True)
class PersonConfig:
    """One scripted person (the target or a distractor)."""

    name: str = field(metadata=dict(doc="unique name, without / or , (MuJoCo names get prefix person/<name>/)"))
    body: Literal["cylinder", "mesh"] = field(default="mesh", metadata=dict(
        doc="cylinder = the paper's vertical cylinder; mesh = articulated walking figure"))
    height: float | Uniform = field(default=1.70, metadata=dict(
        doc="body height", unit="m", range=(1.2, 2.1)))
    shoulder_width: float | Uniform = field(default=0.45, metadata=dict(
        doc="outer width across the shoulders and upper arms (cylinder: its diameter)",
        unit="m", range=(0.3, 0.7)))
    appearance: Appearance = field(default_factory=Appearance, metadata=dict(
        doc="clothes (ignored when `like` is set: derived from that person)"))
    like: str | None = field(default=None, metadata=dict(
        doc="name of a person this one is a look-alike of"))
    similarity: float | Uniform = field(default=1.0, metadata=dict(
        doc="look-alike similarity: 1 identical clothes, 0.5 same lower body, 0 independent; "
            "above 0.5 each top colour moves (1 - s) in RGB, below it each lower-body colour "
            "(0.5 - s) (docs/world.md)",
        range=(0.0, 1.0)))
    start: StartPose = field(default_factory=StartPose, metadata=dict(doc="initial pose"))
    path: tuple[Step, ...] = field(default=(), metadata=dict(
        doc="steps: {to: [x, y], speed}, {wait: s}, {turn: rad}, {approach_robot: m, speed}"))
    loop: bool = field(default=False, metadata=dict(doc="restart the path after its last step"))
    events: tuple[Event, ...] = field(default=(), metadata=dict(
        doc="timed events: {at: s, jacket: bool}, {at: s, speed_scale: factor}"))
    speed_scale: float | Uniform = field(default=1.0, metadata=dict(
        doc="factor on every path speed", range=(0.1, 3.0)))
    react: Literal["none", "social_force", "orca"] = field(default="none", metadata=dict(
        doc="none = walk the script regardless; social_force / orca = keep to the script where "
            "she can, stepping around the robot and the other people (sim/humans/crowd.py)"))

    def __post_init__(self):
        if not self.name or "/" in self.name or "," in self.name or self.name.strip() != self.name:
            raise ValueError(f"person name {self.name!r} must be non-empty, without '/' (MuJoCo names), "
                             "',' (bags list the names comma-separated) or surrounding spaces")
        if self.like == self.name:
            raise ValueError(f"person {self.name!r} cannot be a look-alike of itself")
        if self.loop and not any(isinstance(s, (WalkTo, Wait, ApproachRobot))
                                 for s in self.path):
            raise ValueError("loop: true needs a path with a to, wait or approach_robot step")
