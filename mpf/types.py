"""Plain data passed between pipeline stages and backends.

Conventions: SI units, angles in radians, REP-103 frames (x forward, y left, z up),
image pixels (u right, v down), boxes ``[u_tl, v_tl, u_br, v_br]`` in float pixels.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from mpf.camera import CameraModel

KEYPOINT_NAMES = ("neck", "left_ankle", "right_ankle")
"""Row order of ``Detection.keypoints``."""


@dataclass(frozen=True)
class Pose2D:
    """Planar pose: position (m) and heading (rad) in some fixed frame (odom or world)."""

    x: float
    y: float
    yaw: float


@dataclass(frozen=True)
class Odometry:
    """Wheel (or filtered) odometry of base_link in the odom frame.

    ``v`` (m/s) and ``w`` (rad/s) are the body-frame forward and yaw rates.
    """

    stamp: float
    pose: Pose2D
    v: float
    w: float


@dataclass(frozen=True)
class Command:
    """Base velocity command: forward speed ``v`` (m/s) and yaw rate ``w`` (rad/s)."""

    v: float
    w: float

    @staticmethod
    def zero() -> "Command":
        return Command(0.0, 0.0)


@dataclass(frozen=True)
class Frame:
    """One colour camera frame as a backend delivers it.

    image : (H, W, 3) uint8, RGB.
    stamp : capture time (s); the frame reaches the pipeline later by the latency.
    odom  : robot odometry at the capture time (the backend interpolates it).
    """

    image: np.ndarray
    stamp: float
    seq: int
    camera: CameraModel
    odom: Odometry


@dataclass(frozen=True)
class Detection:
    """A person box from a detector.

    box       : (4,) float, [u_tl, v_tl, u_br, v_br] pixels.
    score     : detector confidence in [0, 1].
    keypoints : (3, 3) float rows (u, v, visible) in KEYPOINT_NAMES order, or None
                when the detector gives none; ``visible`` is 0.0 or 1.0.
    """

    box: np.ndarray
    score: float
    keypoints: np.ndarray | None = field(default=None)


@dataclass(frozen=True)
class TargetEstimate:
    """The pipeline's belief about the target in one frame.

    position, velocity : (2,) odom-frame position (m) and velocity (m/s) at ``stamp``.
    box : (4,) the target track's last box [u_tl, v_tl, u_br, v_br] (px).
    score : the classifier's score of the target (None during initial selection).
    observed : stamp (s) of the last detection that corrected the target's track (None:
    ``stamp``); while her track coasts it falls behind ``stamp``, and the controller
    treats the estimate as that old.
    """

    stamp: float
    track_id: int
    position: np.ndarray
    velocity: np.ndarray
    box: np.ndarray
    score: float | None
    observed: float | None = None
