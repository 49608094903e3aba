"""Height-based people tracker (Koide et al. 2020, the HEIGHT_CCF baseline).

State ``[x, y, h, vx, vy]`` in odom (m, m, m, m/s, m/s): ground position, neck height
and ground velocity, constant velocity, estimated with filterpy's unscented Kalman
filter (Merwe scaled sigma points). The measurement stacks the pixels (u, v) of the
neck, the projection of (x, y, h), and of the ankles, the projection of (x, y, 0), as
far as the detector saw them: neck and ankle, neck only or ankle only (the mean of the
visible ankles). A track starts only from a detection whose ankle is visible and whose
box keeps a margin from the image border, so nobody is tracked whose feet are not in
view: the close-range weakness of this baseline.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import partial

import numpy as np
from filterpy.kalman import MerweScaledSigmaPoints, UnscentedKalmanFilter, unscented_transform

from mpf.camera import CameraModel
from mpf.tracker.association import AssociationConfig, Innovation
from mpf.tracker.core import Tracker
from mpf.tracker.geometry import OverlapConfig, base_to_odom, odom_to_base
from mpf.tracker.kalman import MotionConfig, cv_process_noise, cv_transition
from mpf.tracker.lifecycle import LifecycleConfig
from mpf.types import Detection, Pose2D

_PLANAR = [0, 1, 3, 4]
"""Indices of [x, y, vx, vy] in the state [x, y, h, vx, vy]."""


@dataclass(frozen=True)
class HeightTrackerConfig:
    """Configuration of the height-based tracker (defaults: Koide et al.'s values).

    A ``motion`` mapping in YAML replaces the whole default below (fields it leaves out
    take MotionConfig's own defaults).
    """

    motion: MotionConfig = field(
        default_factory=lambda: MotionConfig(process_noise="per_step",
                                             per_step_var=(0.03, 0.03, 0.01, 0.01)),
        metadata=dict(doc="process noise of x, y, vx, vy (default: per_step 0.03, 0.03, "
                          "0.01, 0.01, Koide et al.)"))
    height_var: float = field(default=1e-10, metadata=dict(
        doc="neck-height process variance, per frame (per_step) or per second "
            "(white_acceleration)", unit="m^2 or m^2/s", range=(0.0, None)))
    initial_height: float = field(default=1.6, metadata=dict(
        doc="neck height h of a new track", unit="m", range=(0.1, 3.0)))
    init_position_var: float = field(default=0.5, metadata=dict(
        doc="initial position variance per axis", unit="m^2", range=(1e-6, None)))
    init_height_var: float = field(default=0.1, metadata=dict(
        doc="initial neck-height variance", unit="m^2", range=(1e-6, None)))
    init_velocity_var: float = field(default=1.0, metadata=dict(
        doc="initial velocity variance per axis", unit="m^2/s^2", range=(1e-6, None)))
    pixel_var: float = field(default=100.0, metadata=dict(
        doc="measurement noise per keypoint pixel coordinate", unit="px^2",
        range=(1e-6, None)))
    border_margin: float = field(default=10.0, metadata=dict(
        doc="a new track's box must keep this distance from every image border", unit="px",
        range=(0.0, None)))
    sigma_alpha: float = field(default=0.1, metadata=dict(
        doc="Merwe sigma-point spread alpha", range=(1e-4, 1.0)))
    sigma_beta: float = field(default=2.0, metadata=dict(
        doc="Merwe sigma-point beta (2 is optimal for Gaussians)", range=(0.0, None)))
    sigma_kappa: float = field(default=0.0, metadata=dict(
        doc="Merwe sigma-point kappa", range=(None, None)))
    overlap: OverlapConfig = field(
        default_factory=lambda: OverlapConfig(rule="off"),
        metadata=dict(doc="overlapped-box filter (default off: not part of the baseline)"))
    association: AssociationConfig = field(
        default_factory=AssociationConfig,
        metadata=dict(doc="gating and assignment; gate_distance in px per keypoint"))
    lifecycle: LifecycleConfig = field(
        default_factory=LifecycleConfig, metadata=dict(doc="confirmation and deletion"))


@dataclass(frozen=True)
class KeypointMeasurement:
    """Stacked keypoint pixels of one detection and the frame geometry to predict them.

    z : (2 k,) px, [u, v] per part.  parts : names in ("neck", "ankle"), in z's order.
    cov : (2 k, 2 k) px^2 measurement noise.
    """

    z: np.ndarray
    parts: tuple[str, ...]
    camera: CameraModel
    pose: Pose2D
    cov: np.ndarray


def project_parts(state: np.ndarray, parts: tuple[str, ...], camera: CameraModel,
                  pose: Pose2D) -> np.ndarray:
    """(5,) or (N, 5) states -> (2 k,) or (N, 2 k) predicted pixels [u, v] of ``parts``
    (NaN when behind the camera)."""
    states = np.atleast_2d(state)
    ground = odom_to_base(states[:, :2], pose)
    heights = {"neck": states[:, 2], "ankle": np.zeros(len(states))}
    points = np.stack([np.column_stack([ground, heights[p]]) for p in parts], axis=1)
    uv, _ = camera.project(points.reshape(-1, 3))
    out = uv.reshape(len(states), 2 * len(parts))
    return out[0] if np.ndim(state) == 1 else out


def ground_point(uv: np.ndarray, camera: CameraModel, pose: Pose2D) -> np.ndarray | None:
    """Odom (2,) point where the ray through pixel ``uv`` meets the floor, or None."""
    k = camera.intrinsics
    ray_optical = np.array([(uv[0] - k.cx) / k.fx, (uv[1] - k.cy) / k.fy, 1.0])
    origin = camera.mount.translation()
    ray = camera.optical_to_base(ray_optical)[0] - origin
    if not ray[2] < 0:
        return None
    hit = origin - origin[2] / ray[2] * ray
    return base_to_odom(hit[:2], pose)[0]


def _constant_velocity(state: np.ndarray, dt: float) -> np.ndarray:
    out = state.copy()
    out[_PLANAR] = cv_transition(dt) @ state[_PLANAR]
    return out


class HeightFilter:
    """UKF of one track (implements ``core.TrackFilter``)."""

    def __init__(self, mean: np.ndarray, cov: np.ndarray, cfg: HeightTrackerConfig):
        points = MerweScaledSigmaPoints(5, cfg.sigma_alpha, cfg.sigma_beta, cfg.sigma_kappa)
        self._ukf = UnscentedKalmanFilter(dim_x=5, dim_z=4, dt=0.0, hx=None,
                                          fx=_constant_velocity, points=points)
        self._ukf.x, self._ukf.P = mean, cov
        self._cfg = cfg

    def predict(self, dt: float) -> None:
        q = np.zeros((5, 5))
        q[np.ix_(_PLANAR, _PLANAR)] = cv_process_noise(dt, self._cfg.motion)
        per_step = self._cfg.motion.process_noise == "per_step"
        q[2, 2] = self._cfg.height_var * (1.0 if per_step else dt)
        self._ukf.Q = q
        self._ukf.predict(dt=dt)

    def innovation(self, measurement: KeypointMeasurement) -> Innovation:
        sigmas_h = self._hx(measurement)(self._ukf.sigmas_f)
        if not np.all(np.isfinite(sigmas_h)):  # some sigma point behind the camera
            nan = np.full_like(measurement.z, np.nan)
            return Innovation(nan, np.full((len(nan), len(nan)), np.nan))
        zp, s = unscented_transform(sigmas_h, self._ukf.Wm, self._ukf.Wc, measurement.cov)
        return Innovation(measurement.z - zp, s)

    def correct(self, measurement: KeypointMeasurement) -> None:
        self._ukf.update(measurement.z, R=measurement.cov, hx=self._hx(measurement))
        self._ukf.P = (self._ukf.P + self._ukf.P.T) / 2

    @staticmethod
    def _hx(m: KeypointMeasurement):
        return partial(project_parts, parts=m.parts, camera=m.camera, pose=m.pose)

    def position(self) -> np.ndarray:
        return self._ukf.x[:2]

    def velocity(self) -> np.ndarray:
        return self._ukf.x[3:]

    def position_cov(self) -> np.ndarray:
        return self._ukf.P[:2, :2]

    def trace(self) -> float:
        return float(np.trace(self._ukf.P))

    def height(self) -> float:
        return float(self._ukf.x[2])


def _visible(keypoints: np.ndarray, row: int) -> bool:
    return bool(keypoints[row, 2] > 0.5 and np.all(np.isfinite(keypoints[row, :2])))


class HeightModel:
    """Keypoints -> pixel measurement; tracks start only with a visible ankle."""

    def __init__(self, cfg: HeightTrackerConfig):
        self._cfg = cfg

    def measure(self, detection: Detection, camera: CameraModel, pose: Pose2D,
                boxes: np.ndarray) -> KeypointMeasurement | None:
        """Keypoints -> measurement; the frame's ``boxes`` are not needed (a hidden ankle is
        not a keypoint)."""
        kp = detection.keypoints
        if kp is None:
            return None
        kp = np.asarray(kp, dtype=float)
        parts, pixels = [], []
        if _visible(kp, 0):
            parts.append("neck")
            pixels.append(kp[0, :2])
        ankles = [kp[row, :2] for row in (1, 2) if _visible(kp, row)]
        if ankles:
            parts.append("ankle")
            pixels.append(np.mean(ankles, axis=0))
        if not parts:
            return None
        return KeypointMeasurement(np.concatenate(pixels), tuple(parts), camera, pose,
                                   np.eye(2 * len(parts)) * self._cfg.pixel_var)

    def start(self, detection: Detection, measurement: KeypointMeasurement,
              camera: CameraModel, pose: Pose2D) -> HeightFilter | None:
        cfg = self._cfg
        if "ankle" not in measurement.parts or not self._inside(detection.box, camera, cfg):
            return None
        ankle = measurement.z[2 * measurement.parts.index("ankle"):][:2]
        ground = ground_point(ankle, camera, pose)
        if ground is None:
            return None
        mean = np.array([ground[0], ground[1], cfg.initial_height, 0.0, 0.0])
        cov = np.diag([cfg.init_position_var, cfg.init_position_var, cfg.init_height_var,
                       cfg.init_velocity_var, cfg.init_velocity_var])
        return HeightFilter(mean, cov, cfg)

    @staticmethod
    def _inside(box: np.ndarray, camera: CameraModel, cfg: HeightTrackerConfig) -> bool:
        m, k = cfg.border_margin, camera.intrinsics
        u_tl, v_tl, u_br, v_br = (float(v) for v in box)
        return u_tl >= m and v_tl >= m and u_br <= k.width - m and v_br <= k.height - m


class HeightTracker(Tracker):
    """Koide et al.'s height-based multi-person tracker, built from a ``HeightTrackerConfig``."""

    def __init__(self, cfg: HeightTrackerConfig = HeightTrackerConfig()):
        super().__init__(HeightModel(cfg), cfg.overlap, cfg.association, cfg.lifecycle)
