"""Differential-drive kinematics and wheel odometry, as a diff_drive_controller computes them.

Pure numerics (no MuJoCo): the caller reads the wheel angles and passes them in.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from mpf.types import Odometry, Pose2D


@dataclass(frozen=True)
class DiffDriveGeometry:
    """Wheel radius (m) and separation between the wheel centres (m)."""

    radius: float
    separation: float

    def wheel_speeds(self, v: float, w: float) -> tuple[float, float]:
        """Body (v m/s, w rad/s) -> (left, right) wheel angular speeds (rad/s)."""
        half = w * self.separation / 2
        return (v - half) / self.radius, (v + half) / self.radius

    def body_motion(self, d_left: float, d_right: float) -> tuple[float, float]:
        """(left, right) wheel angle increments (rad) -> (distance m, heading change rad)."""
        left, right = d_left * self.radius, d_right * self.radius
        return (left + right) / 2, (right - left) / self.separation


class WheelOdometry:
    """Dead reckoning from wheel angles; pose in the odom frame, starting at (0, 0, 0)."""

    def __init__(self, geometry: DiffDriveGeometry, left: float, right: float, stamp: float):
        self._geometry = geometry
        self._left, self._right = left, right
        self._x = self._y = self._heading = 0.0
        self._stamp, self._yaw, self._v, self._w = stamp, 0.0, 0.0, 0.0
        self._latest: Odometry | None = None

    @property
    def latest(self) -> Odometry:
        """The most recent estimate."""
        if self._latest is None:
            self._latest = Odometry(self._stamp, Pose2D(self._x, self._y, self._yaw), self._v, self._w)
        return self._latest

    def update(self, left: float, right: float, stamp: float) -> Odometry:
        """Integrate to the wheel angles (rad) ``left``, ``right`` read at ``stamp`` (s).

        Each interval is integrated exactly as an arc of constant curvature; the
        velocities are the interval's mean rates (zero for a zero-length interval).
        """
        self.advance(left, right, stamp)
        return self.latest

    def advance(self, left: float, right: float, stamp: float) -> None:
        """``update`` without building the Odometry (``latest`` builds it on demand)."""
        distance, turn = self._geometry.body_motion(left - self._left, right - self._right)
        heading = self._heading
        if abs(turn) < 1e-9:
            mid = heading + turn / 2
            self._x += distance * math.cos(mid)
            self._y += distance * math.sin(mid)
        else:
            arc = distance / turn
            self._x += arc * (math.sin(heading + turn) - math.sin(heading))
            self._y -= arc * (math.cos(heading + turn) - math.cos(heading))
        self._heading = heading = heading + turn
        dt = stamp - self._stamp
        if dt > 0:
            self._v, self._w = distance / dt, turn / dt
        else:
            self._v = self._w = 0.0
        self._left, self._right = left, right
        self._stamp = stamp
        self._yaw = math.remainder(heading, 2 * math.pi)
        self._latest = None
