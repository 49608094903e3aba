"""Width-based observation model: a person box -> a ground position with covariance.

The person is a vertical cylinder of known width ``r`` (paper sec. "Width-based People
Tracking" and appendix A). Two range models are offered:

* ``flat`` (paper eq. 1): depth ``z = fx r / (u_br - u_tl)`` and lateral offset
  ``x = z (u_c - c_x) / fx`` in the camera frame, with ``u_c`` the box centre column.
  It treats the person as a flat board of width r facing the camera, so it reads the
  depth of the silhouette's tangent points, short of the centre by about r^2/(8 z)
  (4 % at 1 m, 16 % at 0.5 m) and more off-axis.
* ``cylinder``: the exact inverse for a vertical cylinder of diameter r seen by a level
  camera. The box edges are the tangent rays at bearings ``a_l, a_r``
  (``tan a = (u - c_x) / fx``); the centre lies on the bisector bearing at range
  ``(r / 2) / sin((a_r - a_l) / 2)``. It equals eq. 1 to first order in r / z.

The camera-frame point (lateral, depth) is lifted to 3-D through the box centre row
(exact for a level camera, an approximation when the camera is pitched), moved to
base_link through the mount and to odom through the odometry pose. Because the
processed measurement is an odom position, the Kalman filter's H = [I 0] is linear.

Noise (``noise = "range"``, first-order propagation, uncorrelated terms): with range d
along the bearing, the radial variance is ``(d^2 s_w / (fx r))^2 + (d s_rel)^2`` (box
width pixel noise s_w, relative spread s_rel of people's true width) and the tangential
variance is ``(d s_u / fx)^2`` (box centre pixel noise s_u). The ellipse is aligned with
the line of sight. ``noise = "constant"`` uses the reference code's diagonal R.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from mpf.camera import CameraModel
from mpf.tracker.geometry import base_to_odom, rotation2d
from mpf.types import Pose2D


@dataclass(frozen=True)
class WidthObservationConfig:
    """Person-width observation model and its measurement noise."""

    real_width: float = field(default=0.55, metadata=dict(
        doc="assumed body width r of every person (reference code: 0.55)", unit="m",
        range=(0.1, 2.0)))
    range_model: Literal["cylinder", "flat"] = field(default="cylinder", metadata=dict(
        doc="cylinder: exact silhouette inverse of a vertical cylinder of diameter r; "
            "flat: paper eq. 1, z = fx r / box width"))
    noise: Literal["range", "constant"] = field(default="range", metadata=dict(
        doc="range: covariance grows with range from the pixel and width noises below; "
            "constant: diag(constant_var, constant_var) in base_link (reference code)"))
    width_px_std: float = field(default=4.0, metadata=dict(
        doc="std of the box width (range noise)", unit="px", range=(0.0, None)))
    center_px_std: float = field(default=3.0, metadata=dict(
        doc="std of the box centre column (range noise)", unit="px", range=(0.0, None)))
    width_rel_std: float = field(default=0.05, metadata=dict(
        doc="relative std of people's true width around real_width (range noise); on the "
            "near side when far_rel_std differs", range=(0.0, 1.0)))
    far_rel_std: float = field(default=0.05, metadata=dict(
        doc="the same on the far side, used when a box reads her farther than the track "
            "predicts (a body side-on, a legs-only view, partial occlusion make boxes narrower, "
            "not wider); the simulator's people measure 0.16 near and 0.33 far "
            "(experiments/width_range_error.py; docs/pipeline.md has what those values do)",
        range=(0.0, 1.0)))
    constant_var: float = field(default=0.5, metadata=dict(
        doc="variance per axis for noise = constant (reference code: 0.5)", unit="m^2",
        range=(1e-6, None)))
    side_cut: Literal["edge", "width", "drop"] = field(default="edge", metadata=dict(
        doc="a box reaching the image's left or right side (within side_cut_px) is truncated: "
            "its width reads the range too far, so it only bounds the range from above. edge: "
            "such a box measures the bearing of its inner edge and that bound, the track's "
            "prediction supplies the range within it (EdgeMeasurement); width: use its width "
            "like any box's (paper); drop: ignore it"))
    side_cut_px: float = field(default=10.0, metadata=dict(
        doc="a box edge within max(side_cut_px, side_cut_share x box width) of the image's side "
            "counts as cut by it (detectors place the edges of a cut box a few pixels either "
            "side of it, more the larger the box)", unit="px", range=(0.0, None)))
    occluder_cut: bool = field(default=False, metadata=dict(
        doc="a box edge inside a wider box of the same frame (a nearer person hiding her) "
            "counts as cut like the image side (ours, off by default: docs/pipeline.md has "
            "what it does)"))
    side_cut_share: float = field(default=0.08, metadata=dict(
        doc="see side_cut_px", range=(0.0, 1.0)))
    edge_continuation: float = field(default=0.25, metadata=dict(
        doc="a box cut by the image side only continues a track updated within this long "
            "(it measures a bearing, so it cannot tell which of several coasting tracks, "
            "nor where along its ray, a person re-entering the view is)", unit="s",
        range=(0.0, None)))
    min_range: float = field(default=0.5, metadata=dict(
        doc="nearest a person's centre can be to the camera (the robot's body is in the way; "
            "the Dingo's camera sits over its centre: half width 0.26 + body radius 0.25); "
            "edge measurements are held at least this far", unit="m", range=(0.0, None)))


@dataclass(frozen=True)
class GroundMeasurement:
    """A processed measurement: person ground position in odom with its covariance.

    position : (2,) m, odom frame.  cov : (2, 2) m^2, odom frame.
    origin : (2,) camera centre in odom (m), or None.  far_cov : (2, 2) m^2, the
    covariance when a track predicts her nearer ``origin`` than ``position`` (a box
    width reads far more often than near), or None: ``cov`` always.
    """

    position: np.ndarray
    cov: np.ndarray
    origin: np.ndarray | None = None
    far_cov: np.ndarray | None = None

    def at(self, predicted: np.ndarray | None) -> "GroundMeasurement":
        """The measurement to fuse given a track's (2,) predicted position (None: a new
        track): itself (its ``cov``), or with ``far_cov`` when the prediction is the nearer."""
        if predicted is None or self.far_cov is None or \
                np.hypot(*(predicted - self.origin)) >= np.hypot(*(self.position - self.origin)):
            return self
        return GroundMeasurement(self.position, self.far_cov)


@dataclass(frozen=True)
class EdgeMeasurement:
    """A box cut on one side, by the image's side or by a nearer person's box: only its
    other edge is a true silhouette edge.

    The person's centre lies ``radius`` beside the edge's tangent ray, at a range (from
    the camera, m, in the ground plane) of at most ``max_range`` (the width range of
    the truncated box) and at least ``min_range``. Given a track's predicted position,
    ``at`` places her on that locus at the predicted range clipped to those bounds: the
    bearing is measured, the range only where a bound is reached; ``constrain`` gives
    the track's state after it.

    origin : (2,) camera centre in odom (m).  bearing : odom angle of the edge ray (rad).
    side : +1 when the body lies counter-clockwise of the ray (cut at the image's left),
    -1 when clockwise.  bound_radial_var : radial variance (m^2) at the bound.
    bearing_var : variance of the edge ray's angle (rad^2).
    """

    origin: np.ndarray
    bearing: float
    side: int
    max_range: float
    min_range: float
    radius: float
    bound_radial_var: float
    bearing_var: float

    def at(self, predicted: np.ndarray | None) -> GroundMeasurement:
        """The ground measurement on the locus at ``predicted``'s range (None: the bound)."""
        lo = self._lower()
        wanted = self.max_range if predicted is None else float(np.hypot(*(predicted - self.origin)))
        d = min(max(wanted, lo), self.max_range)
        bounded = predicted is None or d != wanted
        angle = self.bearing + self.side * math.asin(min(self.radius / d, 1.0))
        radial = np.array([math.cos(angle), math.sin(angle)])
        axes = np.column_stack([radial, [-radial[1], radial[0]]])
        radial_var = self.bound_radial_var if bounded else ((self.max_range - lo) / 2) ** 2
        cov = axes @ np.diag([radial_var, d * d * self.bearing_var]) @ axes.T
        return GroundMeasurement(self.origin + d * radial, cov)

    def constrain(self, prior: np.ndarray, corrected: np.ndarray, resolved: GroundMeasurement) -> np.ndarray:
        """The (4,) state ``[x, y, vx, vy]`` after this measurement, from the predicted
        ``prior`` and its Kalman-``corrected`` version, limited to what a bearing observes.

        The position is ``resolved``'s, the locus point at the prior's range clipped to the
        bounds (``at(prior)``, which the correction fused). The velocity takes the correction across the line of sight but keeps
        the prior's component along it: the range is not observed, so the filter could
        only change it through its correlations, which, as the locus curves, slow a
        person walking beside the robot until her track drifts into its path.
        """
        position = resolved.position
        radial = (position - self.origin) / float(np.hypot(*(position - self.origin)))
        velocity = corrected[2:] + radial * float((prior[2:] - corrected[2:]) @ radial)
        return np.concatenate([position, velocity])

    def _lower(self) -> float:
        """The range's lower bound (m): min_range, at least just off the body's radius."""
        return min(max(self.min_range, 1.05 * self.radius), self.max_range)


def camera_point(box: np.ndarray, camera: CameraModel,
                 cfg: WidthObservationConfig) -> tuple[float, float]:
    """(4,) box -> person centre (lateral x, depth z) in the optical frame's x-z plane (m).

    Raises ValueError for a box of non-positive width.
    """
    u_tl, _, u_br, _ = (float(v) for v in box)
    if not u_br > u_tl:
        raise ValueError(f"box {box} has non-positive width")
    k = camera.intrinsics
    r = cfg.real_width
    if cfg.range_model == "flat":
        z = k.fx * r / (u_br - u_tl)
        return z * ((u_tl + u_br) / 2 - k.cx) / k.fx, z
    left = math.atan((u_tl - k.cx) / k.fx)
    right = math.atan((u_br - k.cx) / k.fx)
    rng = (r / 2) / math.sin((right - left) / 2)
    bearing = (left + right) / 2
    return rng * math.sin(bearing), rng * math.cos(bearing)


def range_cov(x: float, z: float, camera: CameraModel, cfg: WidthObservationConfig,
              rel_std: float) -> np.ndarray:
    """(2, 2) ``noise = "range"`` covariance (m^2) of the optical-frame (x, z) point, with
    ``rel_std`` the relative range std of the width (``cfg.width_rel_std`` or ``far_rel_std``)."""
    fx = camera.intrinsics.fx
    d = math.hypot(x, z)
    radial = (d * d * cfg.width_px_std / (fx * cfg.real_width)) ** 2 + (d * rel_std) ** 2
    tangential = (d * cfg.center_px_std / fx) ** 2
    # the line of sight is the unit vector (x, z) / d; its normal in the x-z plane is (z, -x) / d
    axes = np.array([[x, z], [z, -x]]).T / d
    return axes @ np.diag([radial, tangential]) @ axes.T


def _optical_xz_to_base_xy(camera: CameraModel) -> np.ndarray:
    """(2, 2) linear map from optical (x, z) offsets to base_link (x, y) offsets."""
    axes = camera.optical_to_base(np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]))
    return (axes - camera.mount.translation())[:, :2].T


def measure_box(box: np.ndarray, camera: CameraModel, pose: Pose2D,
                cfg: WidthObservationConfig) -> GroundMeasurement:
    """(4,) box seen by ``camera`` with base_link at ``pose`` -> odom ground measurement.

    With ``noise = "constant"`` the covariance is isotropic, hence the same in every frame.
    """
    x, z = camera_point(box, camera, cfg)
    v_c = (float(box[1]) + float(box[3])) / 2
    k = camera.intrinsics
    optical = np.array([x, z * (v_c - k.cy) / k.fy, z])
    base_xy = camera.optical_to_base(optical)[0, :2]
    rot = rotation2d(pose.yaw)
    position = base_to_odom(base_xy, pose)[0]
    if cfg.noise == "constant":
        return GroundMeasurement(position, np.eye(2) * cfg.constant_var)
    to_odom = rot @ _optical_xz_to_base_xy(camera)
    near = to_odom @ range_cov(x, z, camera, cfg, cfg.width_rel_std) @ to_odom.T
    if cfg.far_rel_std == cfg.width_rel_std:  # symmetric noise: one covariance for every track
        return GroundMeasurement(position, near)
    far = to_odom @ range_cov(x, z, camera, cfg, cfg.far_rel_std) @ to_odom.T
    origin = base_to_odom(camera.mount.translation()[None, :2], pose)[0]
    return GroundMeasurement(position, near, origin, far)


def occluded_sides(box: np.ndarray, boxes: np.ndarray, margin: float) -> tuple[bool, bool]:
    """Whether the (4,) box's left and right edges lie inside a wider box of ``boxes``
    (M, 4; it may hold the box itself, which is not wider), by more than ``margin`` px:
    there a nearer person hides her, so the edge is that person's, not her silhouette's."""
    left = right = False
    for o in np.asarray(boxes, dtype=float).reshape(-1, 4):
        if o[2] - o[0] > box[2] - box[0]:
            left = left or o[0] + margin < box[0] < o[2] - margin
            right = right or o[0] + margin < box[2] < o[2] - margin
    return left, right


def measure_detection_box(box: np.ndarray, camera: CameraModel, pose: Pose2D,
                          cfg: WidthObservationConfig,
                          boxes: np.ndarray = np.zeros((0, 4))) -> GroundMeasurement | EdgeMeasurement | None:
    """(4,) box -> its measurement under ``cfg.side_cut``: a ``GroundMeasurement``, an
    ``EdgeMeasurement`` for a box cut on one side (by the image's side or, with
    ``cfg.occluder_cut``, by a wider box of the frame's ``boxes`` (M, 4) overlapping that
    edge: a nearer person), or None (dropped; also a box cut on both sides when one of
    them is an occluder's: no edge of hers is seen)."""
    k = camera.intrinsics
    margin = max(cfg.side_cut_px, cfg.side_cut_share * float(box[2] - box[0]))
    hidden_left, hidden_right = occluded_sides(box, boxes, margin) \
        if cfg.occluder_cut and cfg.side_cut != "width" else (False, False)
    cut_left = box[0] <= margin or hidden_left
    cut_right = box[2] >= k.width - margin or hidden_right
    if cut_left and cut_right and (hidden_left or hidden_right):
        return None
    if cfg.side_cut == "width" or cut_left == cut_right:  # uncut, or cut by both image sides: she is very near
        return measure_box(box, camera, pose, cfg)
    if cfg.side_cut == "drop" or box[2] - box[0] <= margin:  # a sliver has no inner edge
        return None
    bound = measure_box(box, camera, pose, cfg)
    v_c = (float(box[1]) + float(box[3])) / 2
    edge_u = float(box[2] if cut_left else box[0])
    ray = np.array([[0.0, 0.0, 0.0], [(edge_u - k.cx) / k.fx, (v_c - k.cy) / k.fy, 1.0]])
    ends = base_to_odom(camera.optical_to_base(ray)[:, :2], pose)
    origin, direction = ends[0], ends[1] - ends[0]
    max_range = float(np.hypot(*(bound.position - origin)))
    radial = (bound.position - origin) / max_range
    return EdgeMeasurement(
        origin=origin, bearing=math.atan2(direction[1], direction[0]), side=1 if cut_left else -1,
        max_range=max_range, min_range=cfg.min_range, radius=cfg.real_width / 2,
        bound_radial_var=float(radial @ bound.cov @ radial),
        bearing_var=(cfg.center_px_std / k.fx) ** 2)
