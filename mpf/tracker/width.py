"""Width-based people tracker (the paper's): linear Kalman filter on box-width positions.

State ``[x, y, vx, vy]`` in odom (m, m/s), constant velocity; the processed measurement
is the odom ground position of ``width_model.measure_box``, so H = [I 0]; a box cut by
the image's side gives an ``EdgeMeasurement``, resolved against the track's prediction.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import block_diag

from mpf.camera import CameraModel
from mpf.tracker import kalman
from mpf.tracker.kalman import MotionConfig
from mpf.tracker.association import AssociationConfig, Innovation
from mpf.tracker.core import Tracker
from mpf.tracker.geometry import OverlapConfig
from mpf.tracker.lifecycle import LifecycleConfig
from mpf.tracker.width_model import (EdgeMeasurement, GroundMeasurement, WidthObservationConfig,
                                     measure_detection_box)
from mpf.types import Detection, Pose2D


@dataclass(frozen=True)
class WidthTrackerConfig:
    """Configuration of the width-based tracker."""

    observation: WidthObservationConfig = field(
        default_factory=WidthObservationConfig, metadata=dict(doc="box -> position model"))
    motion: MotionConfig = field(
        default_factory=MotionConfig, metadata=dict(doc="constant-velocity process noise"))
    overlap: OverlapConfig = field(
        default_factory=OverlapConfig, metadata=dict(doc="overlapped-box filter (eq. 4)"))
    association: AssociationConfig = field(
        default_factory=lambda: AssociationConfig(gate_floor=0.5), metadata=dict(
            doc="gating and assignment (a 0.5 m gate floor: a person who stood still and walks "
                "off stays on her track)"))
    lifecycle: LifecycleConfig = field(
        default_factory=LifecycleConfig, metadata=dict(doc="confirmation and deletion"))
    init_velocity_var: float = field(default=1.0, metadata=dict(
        doc="initial velocity variance per axis of a new track (its position variance is "
            "the measurement's; reference code: P0 = I)", unit="m^2/s^2", range=(1e-6, None)))


class WidthFilter:
    """Constant-velocity Kalman filter of one track (implements ``core.TrackFilter``).

    ``edge_continuation`` (s): the longest time without a correction after which an
    ``EdgeMeasurement`` may still correct the track.
    """

    def __init__(self, mean: np.ndarray, cov: np.ndarray, motion: MotionConfig, edge_continuation: float):
        self._mean, self._cov, self._motion = mean, cov, motion
        self._edge_continuation = edge_continuation
        self._unseen = 0.0  # s since the last correction

    def predict(self, dt: float) -> None:
        self._mean, self._cov = kalman.predict(self._mean, self._cov, dt, self._motion)
        self._unseen += dt

    def innovation(self, measurement: GroundMeasurement | EdgeMeasurement) -> Innovation:
        if isinstance(measurement, EdgeMeasurement) and self._unseen > self._edge_continuation:
            return Innovation(np.full(2, np.nan), np.eye(2))  # never passes the gate
        z = measurement.at(self._mean[:2])
        return Innovation(*kalman.innovation(self._mean, self._cov, z.position, z.cov))

    def correct(self, measurement: GroundMeasurement | EdgeMeasurement) -> None:
        z = measurement.at(self._mean[:2])
        mean, self._cov = kalman.update(self._mean, self._cov, z.position, z.cov)
        self._mean = measurement.constrain(self._mean, mean, z) if isinstance(measurement, EdgeMeasurement) else mean
        self._unseen = 0.0

    def position(self) -> np.ndarray:
        return self._mean[:2]

    def velocity(self) -> np.ndarray:
        return self._mean[2:]

    def position_cov(self) -> np.ndarray:
        return self._cov[:2, :2]

    def trace(self) -> float:
        return float(np.trace(self._cov))

    def height(self) -> None:
        return None


class WidthModel:
    """Box -> odom ground measurement; every box not cut by the image side may start a track."""

    def __init__(self, cfg: WidthTrackerConfig):
        self._cfg = cfg

    def measure(self, detection: Detection, camera: CameraModel, pose: Pose2D,
                boxes: np.ndarray) -> GroundMeasurement | EdgeMeasurement | None:
        box = np.asarray(detection.box, dtype=float)
        if not box[2] > box[0]:
            return None
        return measure_detection_box(box, camera, pose, self._cfg.observation, boxes)

    def start(self, detection: Detection, measurement: GroundMeasurement | EdgeMeasurement,
              camera: CameraModel, pose: Pose2D) -> WidthFilter | None:
        """A filter at a measured position; a box cut by the image side starts none (it
        bounds her range, it does not measure it)."""
        if isinstance(measurement, EdgeMeasurement):
            return None
        mean = np.concatenate([measurement.position, np.zeros(2)])
        cov = block_diag(measurement.cov, np.eye(2) * self._cfg.init_velocity_var)
        return WidthFilter(mean, cov, self._cfg.motion, self._cfg.observation.edge_continuation)


class WidthTracker(Tracker):
    """The paper's width-based multi-person tracker, built from a ``WidthTrackerConfig``."""

    def __init__(self, cfg: WidthTrackerConfig = WidthTrackerConfig()):
        super().__init__(WidthModel(cfg), cfg.overlap, cfg.association, cfg.lifecycle)
