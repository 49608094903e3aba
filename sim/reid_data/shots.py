"""Random frame compositions for the re-ID stage: camera pose, people, light, boxes.

A frame puts 1-5 people in front of the camera at distances log-uniform in 0.8-8 m and
bearings up to a little beyond the image sides (so some are cut by the border; closer
than about 2.3 m the 0.89 m high camera misses the head or the feet, at 0.8-1.5 m it
sees only legs and torso), any heading, standing or walking; people close in bearing occlude one another and furniture occludes them too.
Each visible person then gets a detector-like box: the segmentation box moved a
quarter of the way toward the unoccluded box and each edge jittered (the oracle
detector's noise model), kept when the detector could find the person at all.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mpf.types import Pose2D
from sim.detector import DetectorNoise
from sim.detector.config import px_scale
from sim.detector.model import detectable, extend_toward, jittered_box
from sim.groundtruth import PersonView
from sim.reid_data.floor import FreeFloor
from sim.reid_data.stage import Placement

DISTANCE_RANGE = (0.8, 8.0)
"""Camera-to-person distance (m), log-uniform."""
BEARING_MAX = 0.72
"""Largest |bearing| (rad) of a person's axis; the image's half-width is 0.61 rad."""
LIGHT_RANGE = (0.3, 1.5)
"""Light level relative to the arena's base lighting, uniform."""
WALK_RANGE = (0.3, 1.8)
"""Walking speed (m/s), uniform; a quarter of the people stand."""
P_STANDING = 0.25
PEOPLE_PER_FRAME = (1, 5)
PERSON_CLEARANCE = 0.2
"""Margin (m) kept between a person's axis and any obstacle."""
MIN_SEPARATION = 0.5
"""Least distance (m) between two people's axes."""
MIN_UNOCCLUDED = 0.3
"""Least unoccluded share of the in-image silhouette of a kept view (detector: 0.15)."""
DETECTOR = DetectorNoise()


@dataclass(frozen=True)
class View:
    """One kept person in one frame: the detector-like box (px) and how it was seen.

    distance m, bearing rad (left +), heading of the person relative to the camera's
    line of sight (rad, 0 = walking away, pi = facing the camera), light level,
    unoccluded share and whether the box touches the image's side or top/bottom.
    """

    index: int
    box: np.ndarray
    distance: float
    bearing: float
    heading: float
    light: float
    unoccluded: float
    side_cut: bool
    vertical_cut: bool


def camera_pose(floor: FreeFloor, rng: np.random.Generator, batch: int = 64) -> Pose2D:
    """A camera pose on free floor looking where at least 5 of 9 probes of the floor
    1.5-5 m ahead within the field of view are free."""
    x0, y0, x1, y1 = floor.bounds
    probes = np.array([[d * np.cos(b), d * np.sin(b)] for d in (1.5, 3.0, 5.0) for b in (-0.4, 0.0, 0.4)])
    while True:
        here = rng.uniform([x0, y0], [x1, y1], size=(batch, 2))
        yaw = rng.uniform(-math.pi, math.pi, size=batch)
        c, s = np.cos(yaw), np.sin(yaw)
        ahead = here[:, None, :] + np.stack([c[:, None] * probes[:, 0] - s[:, None] * probes[:, 1],
                                             s[:, None] * probes[:, 0] + c[:, None] * probes[:, 1]], -1)
        open_ahead = floor.free(ahead.reshape(-1, 2), PERSON_CLEARANCE).reshape(batch, -1).sum(1)
        good = np.flatnonzero(floor.free(here, 0.35) & (open_ahead >= 5))
        if len(good):
            i = good[0]
            return Pose2D(float(here[i, 0]), float(here[i, 1]), float(yaw[i]))


def placements(floor: FreeFloor, camera: Pose2D, candidates: list[int],
               rng: np.random.Generator) -> list[Placement]:
    """1-5 of ``candidates`` (stage indices, in that order) placed in front of ``camera``."""
    wanted = int(rng.integers(PEOPLE_PER_FRAME[0], PEOPLE_PER_FRAME[1] + 1))
    out: list[Placement] = []
    taken: list[np.ndarray] = []
    for index in candidates[:wanted]:
        xy = _free_spot(floor, camera, taken, rng)
        if xy is None:
            continue
        standing = rng.random() < P_STANDING
        speed = 0.0 if standing else float(rng.uniform(*WALK_RANGE))
        pose = Pose2D(float(xy[0]), float(xy[1]), float(rng.uniform(-math.pi, math.pi)))
        out.append(Placement(int(index), pose, speed, float(rng.uniform(0, 2 * math.pi))))
        taken.append(xy)
    return out


def _free_spot(floor: FreeFloor, camera: Pose2D, taken: list[np.ndarray],
               rng: np.random.Generator, distances: int = 12, bearings: int = 8) -> np.ndarray | None:
    """(2,) world point in sight of the camera on free floor, clear of the people
    ``taken``, or None. The distance is drawn first (log-uniform) and only the bearing
    searched, so distances keep their spread where the free floor narrows with range."""
    here = np.array([camera.x, camera.y])
    d = np.exp(rng.uniform(*np.log(DISTANCE_RANGE), size=(distances, 1)))
    b = camera.yaw + rng.uniform(-BEARING_MAX, BEARING_MAX, size=(distances, bearings))
    xy = (here + np.stack([d * np.cos(b), d * np.sin(b)], -1)).reshape(-1, 2)
    ok = floor.free(xy, PERSON_CLEARANCE)
    for t in taken:
        ok &= np.linalg.norm(xy - t, axis=1) >= MIN_SEPARATION
    for i in np.flatnonzero(ok):  # in (distance, bearing) order: the first distance that fits
        if floor.in_sight(here, xy[i:i + 1])[0]:
            return xy[i]
    return None


def detector_box(view: PersonView, width: int, height: int,
                 rng: np.random.Generator) -> np.ndarray | None:
    """The box the simulated detector would give for ``view`` (px), or None when it
    could not find the person or the person is too occluded to stand for an identity."""
    if not detectable(view, DETECTOR, px_scale(height)) or view.unoccluded_fraction < MIN_UNOCCLUDED:
        return None
    box = extend_toward(view.box, view.full_box, DETECTOR.extend_occluded, width, height)
    return jittered_box(box, rng.normal(size=4), DETECTOR.jitter, width, height)


def kept_views(camera: Pose2D, placed: list[Placement], views: list[PersonView], light: float,
               width: int, height: int, rng: np.random.Generator) -> list[View]:
    """The detector-like views of the placed people in one rendered frame."""
    out = []
    for p in placed:
        view = views[p.index]
        box = detector_box(view, width, height, rng)
        if box is None:
            continue
        dx, dy = p.pose.x - camera.x, p.pose.y - camera.y
        bearing = math.atan2(dy, dx) - camera.yaw
        heading = p.pose.yaw - math.atan2(dy, dx)
        margin = 2.0
        side = bool(view.box[0] < margin or view.box[2] > width - margin)
        vertical = bool(view.box[1] < margin or view.box[3] > height - margin)
        out.append(View(p.index, box, math.hypot(dx, dy), _wrap(bearing), _wrap(heading), light,
                        view.unoccluded_fraction, side, vertical))
    return out


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi
