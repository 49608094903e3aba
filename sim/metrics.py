"""Following metrics accumulated from ground truth over an episode."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

FOLLOW_BAND = (1.0, 2.0)
"""Distance band (m) of the Habitat 3.0 following rate."""
FACING = math.radians(30.0)
"""Largest |bearing| (rad) that counts as facing the target."""


@dataclass
class FollowMetrics:
    """Accumulates per-frame and per-control-tick ground truth; ``summary()`` at the end.

    Distances are horizontal, base_link origin to the person's vertical axis (m).
    """

    follow_distance: float
    frames: int = 0
    delivered: int = 0
    target_visible_frames: int = 0
    following_frames: int = 0
    distance_errors: list[float] = field(default_factory=list)
    min_person_distance: float = math.inf
    collisions: int = 0
    obstacle_contacts: int = 0
    path_length: float = 0.0
    _touching: set[int] = field(default_factory=set)
    _on_obstacle: bool = False
    _last_xy: np.ndarray | None = None

    def on_tick(self, robot_xy: np.ndarray, people_xy: np.ndarray, touching: set[int],
                on_obstacle: bool) -> None:
        """Control-rate update: distances, path length, contact onsets per person and
        with walls or furniture."""
        if len(people_xy):
            d = np.linalg.norm(people_xy - robot_xy, axis=1)
            self.min_person_distance = min(self.min_person_distance, float(d.min()))
        self.collisions += len(touching - self._touching)
        self._touching = set(touching)
        self.obstacle_contacts += int(on_obstacle and not self._on_obstacle)
        self._on_obstacle = on_obstacle
        if self._last_xy is not None:
            self.path_length += float(np.linalg.norm(robot_xy - self._last_xy))
        self._last_xy = np.array(robot_xy, float)

    def on_frame(self, target_in_base: np.ndarray, target_visible: bool, delivered: bool) -> None:
        """Camera-rate update with the target's true position in base_link (m)."""
        self.frames += 1
        self.delivered += int(delivered)
        self.target_visible_frames += int(target_visible)
        distance = float(np.hypot(*target_in_base[:2]))
        self.distance_errors.append(abs(distance - self.follow_distance))
        bearing = math.atan2(target_in_base[1], target_in_base[0])
        if FOLLOW_BAND[0] <= distance <= FOLLOW_BAND[1] and abs(bearing) <= FACING:
            self.following_frames += 1

    def summary(self) -> dict[str, float | int]:
        frames = max(self.frames, 1)
        errors = np.array(self.distance_errors) if self.distance_errors else np.zeros(1)
        return {
            "frames": self.frames,
            "frames_delivered": self.delivered,
            "collisions": self.collisions,
            "obstacle_contacts": self.obstacle_contacts,
            "min_person_distance_m": round(self.min_person_distance, 4) if math.isfinite(self.min_person_distance) else None,
            "mean_follow_distance_error_m": round(float(errors.mean()), 4),
            "median_follow_distance_error_m": round(float(np.median(errors)), 4),
            "following_rate": round(self.following_frames / frames, 4),
            "target_visible_ratio": round(self.target_visible_frames / frames, 4),
            "path_length_m": round(self.path_length, 3),
        }
