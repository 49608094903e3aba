"""The simulated Clearpath Dingo-D: its configuration and how it enters a world spec.

The model itself is ``sim/assets/dingo/dingo_d.xml`` (numbers and sources in the README
next to it). ``add_dingo`` attaches it, with every name prefixed ``dingo/``, at the
configured start pose and sets the camera riser from the config. The runtime side
(velocity limits, wheel drive, odometry, ground truth) is ``sim.base_controller``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from mpf.camera import CameraMount
from mpf.configio import Uniform

MODEL_FILE = Path(__file__).parent / "assets" / "dingo" / "dingo_d.xml"
PREFIX = "dingo/"
BASE_LINK_BODY = PREFIX + "base_link"
CAMERA_LINK_BODY = PREFIX + "camera_link"
"""Body with REP-103 camera_link axes (x forward, y left, z up) at the lens."""
ROOT_JOINT = PREFIX + "root"
LEFT_WHEEL_JOINT = PREFIX + "left_wheel_joint"
RIGHT_WHEEL_JOINT = PREFIX + "right_wheel_joint"
LEFT_WHEEL_ACTUATOR = PREFIX + "left_wheel_drive"
RIGHT_WHEEL_ACTUATOR = PREFIX + "right_wheel_drive"
LEFT_WHEEL_BODY = PREFIX + "left_wheel"
RIGHT_WHEEL_BODY = PREFIX + "right_wheel"
WHEEL_GEOMS = (PREFIX + "left_wheel", PREFIX + "right_wheel")
"""Collision cylinders of the drive wheels (same names as their bodies)."""
CASTER_GEOM = PREFIX + "caster"
CHASSIS_GEOM = PREFIX + "chassis"
RISER_GEOMS = (PREFIX + "riser", PREFIX + "riser_visual")

CAMERA_X = 0.0
"""camera_link x in base_link (m); the riser stands on the chassis centre."""
CAMERA_MOUNT_DROP = 0.0125
"""Lens centre above the riser top (m): half the 25 mm D435i housing height."""

_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class StartPose:
    """Initial planar pose of base_link in the world; it also defines the odom frame."""

    x: float | Uniform = field(default=0.0, metadata=dict(
        doc="start x of base_link in the world", unit="m", range=(-100.0, 100.0)))
    y: float | Uniform = field(default=0.0, metadata=dict(
        doc="start y of base_link in the world", unit="m", range=(-100.0, 100.0)))
    yaw: float | Uniform = field(default=0.0, metadata=dict(
        doc="start heading of base_link in the world", unit="rad", range=(-_TWO_PI, _TWO_PI)))


@dataclass(frozen=True)
class BaseLimits:
    """Velocity and acceleration limits of the base controller (Dingo defaults)."""

    max_v: float = field(default=1.3, metadata=dict(
        doc="forward speed limit (both directions)", unit="m/s", range=(0.0, 3.0)))
    max_w: float = field(default=4.0, metadata=dict(
        doc="yaw rate limit (both directions)", unit="rad/s", range=(0.0, 10.0)))
    max_acc_v: float = field(default=1.0, metadata=dict(
        doc="forward acceleration limit", unit="m/s^2", range=(0.01, 10.0)))
    max_acc_w: float = field(default=2.0, metadata=dict(
        doc="yaw acceleration limit", unit="rad/s^2", range=(0.01, 20.0)))


@dataclass(frozen=True)
class OdometryCalibration:
    """Fractional errors of the controller's nominal wheel geometry against the simulated one.

    The controller uses the nominal geometry both to turn (v, w) into wheel speeds and
    to integrate odometry, as diff_drive_controller's radius/separation multipliers do.
    """

    wheel_radius_error: float = field(default=0.0, metadata=dict(
        doc="nominal wheel radius = true radius * (1 + this)", range=(-0.2, 0.2)))
    wheel_separation_error: float = field(default=0.0, metadata=dict(
        doc="nominal wheel separation = true separation * (1 + this)", range=(-0.2, 0.2)))


@dataclass(frozen=True)
class RobotConfig:
    """The scenario's ``robot:`` section."""

    start: StartPose = field(default_factory=StartPose, metadata=dict(
        doc="start pose of base_link in the world"))
    camera_height: float = field(default=0.88, metadata=dict(
        doc="camera_link height above base_link", unit="m", range=(0.2, 2.0)))
    camera_pitch: float = field(default=0.0, metadata=dict(
        doc="camera_link pitch, positive tilts down", unit="rad", range=(-0.8, 0.8)))
    limits: BaseLimits = field(default_factory=BaseLimits, metadata=dict(
        doc="base controller velocity and acceleration limits"))
    cmd_timeout: float = field(default=0.25, metadata=dict(
        doc="after this long without a command the base ramps to a stop", unit="s",
        range=(0.01, 10.0)))
    control_rate: float = field(default=50.0, metadata=dict(
        doc="base controller and wheel odometry update rate", unit="Hz", range=(1.0, 500.0)))
    odometry: OdometryCalibration = field(default_factory=OdometryCalibration, metadata=dict(
        doc="calibration errors of the wheel odometry"))


def camera_mount(cfg: RobotConfig) -> CameraMount:
    """Pose of camera_link in base_link that ``add_dingo`` builds for ``cfg``."""
    return CameraMount(x=CAMERA_X, z=cfg.camera_height, pitch=cfg.camera_pitch)


def add_dingo(spec: mujoco.MjSpec, cfg: RobotConfig) -> None:
    """Attach the Dingo-D to ``spec.worldbody`` resting on z = 0 at ``cfg.start``.

    ``cfg`` must be resolved (floats, no ``Uniform``). Physics options stay the caller's.
    """
    robot = mujoco.MjSpec.from_file(str(MODEL_FILE))
    _mount_camera(robot, camera_mount(cfg))
    start = cfg.start
    frame = spec.worldbody.add_frame(
        pos=[start.x, start.y, _resting_height(robot)],
        quat=[math.cos(start.yaw / 2), 0.0, 0.0, math.sin(start.yaw / 2)])
    spec.attach(robot, prefix=PREFIX, frame=frame)


def _resting_height(robot: mujoco.MjSpec) -> float:
    """base_link height (m) at which the wheels touch z = 0."""
    radius = robot.geom(_local(WHEEL_GEOMS[0])).size[0]
    return float(radius - robot.body(_local(LEFT_WHEEL_BODY)).pos[2])


def _mount_camera(robot: mujoco.MjSpec, mount: CameraMount) -> None:
    """Place camera_link and stretch the riser from the chassis top up to the camera."""
    body = robot.body(_local(CAMERA_LINK_BODY))
    body.pos = mount.translation()
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, mount.rotation().ravel())
    body.quat = quat
    chassis = robot.geom(_local(CHASSIS_GEOM))
    bottom = chassis.pos[2] + chassis.size[2]
    top = mount.z - CAMERA_MOUNT_DROP
    for name in RISER_GEOMS:
        riser = robot.geom(_local(name))
        riser.size[2] = (top - bottom) / 2
        riser.pos = [mount.x, 0.0, (top + bottom) / 2]


def _local(name: str) -> str:
    return name.removeprefix(PREFIX)
