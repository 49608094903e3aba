"""Where the people no confirmed track explains may be: points for the speed caps.

A detection that no confirmed track took this frame is still a person: one just come into
view, one whose track is not yet confirmed, one whose box is cut by the image's side (such a
box never starts a track). The caps take her at her width-range position; a box cut by the
image's side only bounds her range (``EdgeMeasurement``), so she is taken at points of its
locus from the lower bound to the upper one, the upper one lowered to the nearest floor the
camera sees when her feet are below the image (she is nearer than that floor), or at the
single point her feet give when they are in view.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from mpf.camera import CameraModel
from mpf.tracker.geometry import iou_matrix
from mpf.tracker.height import ground_point
from mpf.tracker.track import Track
from mpf.tracker.width_model import EdgeMeasurement, WidthObservationConfig, measure_detection_box
from mpf.types import Detection, Pose2D

LOCUS_POINTS = 8
"""Points taken along the range locus of a box cut by the image's side."""
TARGET_IOU = 0.5
"""A box overlapping the target's by at least this IoU may be hers."""
FEET_MARGIN = 2.0
"""A box whose bottom lies this close (px) to the image's bottom is taken to have its feet cut off."""
BASE = Pose2D(0.0, 0.0, 0.0)
"""The odom pose that makes ``ground_point`` answer in base_link."""


def floor_range(camera: CameraModel, u: float, v: float) -> float | None:
    """Ground-plane distance (m) from the camera to the floor point seen at pixel (u, v),
    or None when that pixel looks at or above the horizon."""
    floor = ground_point(np.array([u, v]), camera, BASE)
    if floor is None:
        return None
    x, y = camera.mount.translation()[:2]
    return float(math.hypot(floor[0] - x, floor[1] - y))


def unclaimed_points(detections: Sequence[Detection], tracks: Sequence[Track], camera: CameraModel,
                     pose: Pose2D, cfg: WidthObservationConfig,
                     target_box: np.ndarray | None = None) -> list[tuple[float, float]]:
    """Odom points (x, y) (m) where the people of the ``detections`` that no confirmed track
    of ``tracks`` took this frame may stand, seen by ``camera`` from the robot at ``pose``;
    a box overlapping ``target_box`` (the target track's last box) by IoU >= TARGET_IOU
    is taken to be hers and left out (her own caps bound the speed toward her)."""
    owned = {t.detection_index for t in tracks if t.confirmed and t.detection_index is not None}
    boxes = np.array([d.box for d in detections], dtype=float).reshape(-1, 4)
    hers = (np.zeros(len(boxes), bool) if target_box is None
            else iou_matrix(boxes, np.asarray(target_box, float).reshape(1, 4))[:, 0] >= TARGET_IOU)
    k = camera.intrinsics
    points: list[tuple[float, float]] = []
    for index, box in enumerate(boxes):
        if index in owned or hers[index]:
            continue
        measured = measure_detection_box(box, camera, pose, cfg, boxes)
        if measured is None:
            continue
        if not isinstance(measured, EdgeMeasurement):
            points.append((float(measured.position[0]), float(measured.position[1])))
            continue
        inner_u = float(box[2] if measured.side > 0 else box[0])
        feet_cut = box[3] >= k.height - FEET_MARGIN
        feet = floor_range(camera, inner_u, float(k.height if feet_cut else box[3]))
        if feet is None:
            ranges = np.linspace(0.0, measured.max_range, LOCUS_POINTS)
        elif feet_cut:
            ranges = np.linspace(0.0, min(feet, measured.max_range), LOCUS_POINTS)
        else:
            ranges = np.array([feet])
        heading = np.array([math.cos(measured.bearing), math.sin(measured.bearing)])
        for r in ranges:  # ``at`` clips each range to the locus' bounds
            x, y = measured.at(measured.origin + r * heading).position
            points.append((float(x), float(y)))
    return points
