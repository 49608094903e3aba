"""The tracker's output: a snapshot of one tracked person, and its base_link view."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Literal

import numpy as np

from mpf.tracker.geometry import odom_to_base, rotation2d
from mpf.types import Pose2D


@dataclass(frozen=True)
class Track:
    """One tracked person at the stamp of the frame that produced it.

    position : (2,) m, velocity : (2,) m/s, cov : (2, 2) m^2 position covariance, all in
    ``frame`` ("odom" as the tracker returns it, "base_link" after ``track_in_base``).
    box : (4,) last matched box [u_tl, v_tl, u_br, v_br] (px).
    hits : detections associated so far, including the one that started the track.
    confirmed : the track has had enough corrections (stays True once set).
    born, last_update : stamps (s) of the first and the latest associated detection.
    age, time_since_update : seconds since ``born`` and since ``last_update``.
    detection_index : index in this frame's detection list of the matched detection, or
                      None when the track was not updated by this frame.
    height : estimated neck height (m) for height-based tracks, None for width-based ones.
    """

    id: int
    position: np.ndarray
    velocity: np.ndarray
    cov: np.ndarray
    box: np.ndarray
    hits: int
    confirmed: bool
    born: float
    last_update: float
    age: float
    time_since_update: float
    detection_index: int | None
    height: float | None = None
    frame: Literal["odom", "base_link"] = "odom"


def track_in_base(track: Track, pose: Pose2D) -> Track:
    """The odom-frame ``track`` seen from base_link at ``pose`` (relative to the robot).

    The velocity stays the person's ground velocity, only expressed in base_link axes
    (the robot's own motion is not subtracted).
    """
    if track.frame != "odom":
        raise ValueError(f"track {track.id} is already in {track.frame}")
    rot = rotation2d(pose.yaw)
    return dataclasses.replace(
        track, position=odom_to_base(track.position, pose)[0],
        velocity=rot.T @ track.velocity, cov=rot.T @ track.cov @ rot, frame="base_link")
