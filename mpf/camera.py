"""Pinhole camera geometry: intrinsics, mounting on base_link, projection.

Frames: base_link (x forward, y left, z up), camera_link (same axes, at the lens),
camera optical frame (z forward, x right, y down), as realsense2_camera publishes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels for an image of ``width`` x ``height``; no distortion."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @property
    def hfov(self) -> float:
        """Horizontal field of view (rad)."""
        return math.atan(self.cx / self.fx) + math.atan((self.width - self.cx) / self.fx)

    @property
    def vfov(self) -> float:
        """Vertical field of view (rad)."""
        return math.atan(self.cy / self.fy) + math.atan((self.height - self.cy) / self.fy)

    def scaled(self, width: int, height: int) -> "CameraIntrinsics":
        """The same lens at another resolution of the same aspect ratio."""
        sx, sy = width / self.width, height / self.height
        return CameraIntrinsics(width, height, self.fx * sx, self.fy * sy,
                                self.cx * sx, self.cy * sy)

    def matrix(self) -> np.ndarray:
        """(3, 3) camera matrix K."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])


D435I_COLOR_640x360 = CameraIntrinsics(640, 360, 459.3, 458.0, 315.7, 178.3)
"""Factory colour intrinsics of one D435i at 640x360 (REFERENCE.md)."""

D435I_COLOR_1280x720 = CameraIntrinsics(1280, 720, 918.6, 916.0, 631.4, 356.7)
"""Factory colour intrinsics of one D435i at 1280x720 (REFERENCE.md)."""


def d435i_intrinsics(width: int, height: int) -> CameraIntrinsics:
    """D435i colour intrinsics at a 16:9 resolution (the factory ones where measured)."""
    if abs(width * 9 - height * 16) > 16:
        raise ValueError(f"D435i colour resolution {width}x{height} is not 16:9")
    for known in (D435I_COLOR_640x360, D435I_COLOR_1280x720):
        if (known.width, known.height) == (width, height):
            return known
    return D435I_COLOR_1280x720.scaled(width, height)


def rotation_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """(3, 3) rotation R = Rz(yaw) Ry(pitch) Rx(roll) (REP-103 fixed-axis rpy)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


OPTICAL_FROM_LINK = np.array([[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]])
"""Rotation taking camera_link coordinates to optical-frame coordinates."""


@dataclass(frozen=True)
class CameraMount:
    """Pose of camera_link in base_link: position (m) and roll/pitch/yaw (rad).

    Positive pitch tilts the camera down (REP-103: rotation about +y).
    """

    x: float = 0.0
    y: float = 0.0
    z: float = 0.88
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0

    def rotation(self) -> np.ndarray:
        """(3, 3) rotation of camera_link in base_link."""
        return rotation_rpy(self.roll, self.pitch, self.yaw)

    def translation(self) -> np.ndarray:
        """(3,) position of camera_link in base_link (m)."""
        return np.array([self.x, self.y, self.z])


@dataclass(frozen=True)
class CameraModel:
    """Intrinsics plus mounting: maps base_link points to pixels and back."""

    intrinsics: CameraIntrinsics
    mount: CameraMount

    def base_to_optical(self, points: np.ndarray) -> np.ndarray:
        """(N, 3) base_link points -> (N, 3) optical-frame points (m)."""
        rel = np.atleast_2d(points) - self.mount.translation()
        link = rel @ self.mount.rotation()  # R^T p for row vectors
        return link @ OPTICAL_FROM_LINK.T

    def optical_to_base(self, points: np.ndarray) -> np.ndarray:
        """(N, 3) optical-frame points -> (N, 3) base_link points (m)."""
        link = np.atleast_2d(points) @ OPTICAL_FROM_LINK
        return link @ self.mount.rotation().T + self.mount.translation()

    def project(self, points_base: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Project (N, 3) base_link points; returns ((N, 2) pixels (u, v), (N,) depth z, m).

        Points with depth <= 0 get NaN pixels.
        """
        opt = self.base_to_optical(points_base)
        z = opt[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = self.intrinsics.fx * opt[:, 0] / z + self.intrinsics.cx
            v = self.intrinsics.fy * opt[:, 1] / z + self.intrinsics.cy
        uv = np.stack([u, v], axis=1)
        uv[z <= 0] = np.nan
        return uv, z
