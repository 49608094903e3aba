"""Scoring a ROS follower from what it publishes: its target points and its commands.

A target point (geometry_msgs/PointStamped in the odom frame, stamped with the frame's
capture time) is taken to the world through the simulator's own odom -> world transform
at that capture (true base_link pose composed with the inverse wheel-odometry pose). It
is correct when the person nearest to it is the target and within ``TARGET_RADIUS``.
"""
from __future__ import annotations

import bisect
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from mpf.tracker.geometry import base_to_odom, odom_to_base
from mpf.types import Pose2D
from sim.backend import Capture

TARGET_RADIUS = 0.75
"""Largest distance (m) from the target's axis at which a target point counts as correct
(a width-based estimate 3 m away errs by up to about 0.4 m)."""
STAMP_TOLERANCE = 1e-4
"""Largest difference (s) between a point's stamp and a capture's to pair them."""
HISTORY = 300
"""Captures kept for pairing (20 s at 15 Hz)."""


def odom_point_to_world(xy_odom: np.ndarray, odom_pose: Pose2D, robot_pose: Pose2D) -> np.ndarray:
    """(2,) odom-frame point -> (2,) world point, with base_link at ``odom_pose`` in odom
    and at ``robot_pose`` in the world at the same instant."""
    return base_to_odom(odom_to_base(np.asarray(xy_odom, float), odom_pose), robot_pose)[0]


@dataclass
class TargetScoring:
    """Pairs target points with captures by stamp; ``summary()`` gives the metrics."""

    target_index: int
    radius: float = TARGET_RADIUS
    points: int = 0
    correct: int = 0
    unpaired: int = 0
    errors: list[float] = field(default_factory=list)
    _stamps: deque = field(default_factory=lambda: deque(maxlen=HISTORY))
    _captures: deque = field(default_factory=lambda: deque(maxlen=HISTORY))

    def on_capture(self, capture: Capture) -> None:
        self._stamps.append(capture.stamp)
        self._captures.append(capture)

    def on_target(self, stamp: float, xy_odom: np.ndarray) -> bool | None:
        """Score one point; None (and counted as unpaired) when no capture has its stamp."""
        stamps = list(self._stamps)
        i = bisect.bisect_left(stamps, stamp - STAMP_TOLERANCE)
        if i == len(stamps) or abs(stamps[i] - stamp) > STAMP_TOLERANCE:
            self.unpaired += 1
            return None
        c = self._captures[i]
        world = odom_point_to_world(xy_odom, c.odom.pose, c.robot_pose)
        people = np.array([[p.pose.x, p.pose.y] for p in c.people])
        distances = np.linalg.norm(people - world, axis=1)
        nearest = int(np.argmin(distances))
        self.points += 1
        self.errors.append(float(distances[self.target_index]))
        ok = bool(nearest == self.target_index and distances[nearest] <= self.radius)
        self.correct += int(ok)
        return ok

    def summary(self, frames_published: int) -> dict:
        return {
            "target_points": self.points,
            "target_points_unpaired": self.unpaired,
            "target_correct_ratio": round(self.correct / self.points, 4) if self.points else None,
            "target_point_ratio": round(self.points / frames_published, 4) if frames_published else None,
            "target_error_m_median": round(float(np.median(self.errors)), 4) if self.errors else None,
            "target_radius_m": self.radius,
        }
