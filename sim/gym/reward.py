"""Reward of the person-following env: named terms that add up to the step reward.

Terms, for a step that covered ``dt`` seconds, with d the true horizontal distance from
base_link to the target's axis (m), D the scenario's ``follow.distance`` (m) and b the
target's bearing in base_link (rad):

- distance  = -w_distance * |d - D| * dt
- bearing   = -w_bearing * |b| / pi * dt
- progress  = w_progress * (|d_prev - D| - |d - D|)   (shaping: error removed this step)
- collision = -w_collision if the robot touched a person during the step
- obstacle  = -w_obstacle if it touched a wall or furniture during the step
- lost      = -w_lost * dt while the target is out of view (see PersonFollowingEnv)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple, Sequence

TERMS = ("distance", "bearing", "progress", "collision", "obstacle", "lost")


@dataclass(frozen=True)
class RewardConfig:
    """Weights of the reward terms (all >= 0; 0 switches a term off)."""

    distance: float = field(default=1.0, metadata=dict(
        doc="weight of -|d - follow.distance| per second", unit="1/(m s)", range=(0.0, None)))
    bearing: float = field(default=0.5, metadata=dict(
        doc="weight of -|bearing| / pi per second", unit="1/s", range=(0.0, None)))
    progress: float = field(default=1.0, metadata=dict(
        doc="weight of the distance error removed during the step", unit="1/m", range=(0.0, None)))
    collision: float = field(default=10.0, metadata=dict(
        doc="penalty of a step in which the robot touched a person (the episode ends)",
        range=(0.0, None)))
    obstacle: float = field(default=1.0, metadata=dict(
        doc="penalty of a step in which the robot touched a wall or furniture", range=(0.0, None)))
    lost: float = field(default=1.0, metadata=dict(
        doc="penalty per second with the target out of view", unit="1/s", range=(0.0, None)))


class StepOutcome(NamedTuple):
    """What one env step did, in ground truth.

    target : (x, y) target position in base_link (m) at the end of the step.
    """

    dt: float
    target: Sequence[float]
    previous_error: float
    touched_person: bool
    touched_obstacle: bool
    target_in_view: bool


def distance_error(target: Sequence[float], follow_distance: float) -> float:
    """|horizontal distance - follow_distance| (m) for an (x, y) base_link position."""
    return abs(math.hypot(target[0], target[1]) - follow_distance)


def reward_terms(cfg: RewardConfig, follow_distance: float, s: StepOutcome) -> dict[str, float]:
    """The terms (names in TERMS) of one step; the reward is their sum."""
    error = distance_error(s.target, follow_distance)
    bearing = math.atan2(s.target[1], s.target[0])
    return {
        "distance": -cfg.distance * error * s.dt,
        "bearing": -cfg.bearing * abs(bearing) / math.pi * s.dt,
        "progress": cfg.progress * (s.previous_error - error),
        "collision": -cfg.collision if s.touched_person else 0.0,
        "obstacle": -cfg.obstacle if s.touched_obstacle else 0.0,
        "lost": 0.0 if s.target_in_view else -cfg.lost * s.dt,
    }
