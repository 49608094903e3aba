"""Runtime of the simulated Dingo-D: command intake, base controller, odometry, ground truth.

``DingoBase`` behaves like ROS diff_drive_controller on the real robot: the latest
cmd_vel is clamped to the velocity limits and ramped at the acceleration limits; after
``cmd_timeout`` without a new command the target becomes zero. The ramped command goes
to the wheel velocity servos through the controller's nominal wheel geometry, and the
same geometry integrates odometry from the simulated wheel angles, so odometry drifts
with wheel slip and calibration error. The robot only moves through wheel contact.

All raw MuJoCo indexing of the robot lives here, behind the accessors below.
"""
from __future__ import annotations

import math

import mujoco
import numpy as np

from mpf.types import Command, Odometry, Pose2D
from sim.odometry import DiffDriveGeometry, WheelOdometry
from sim.robot import (
    CHASSIS_GEOM, LEFT_WHEEL_ACTUATOR, LEFT_WHEEL_BODY, LEFT_WHEEL_JOINT,
    RIGHT_WHEEL_ACTUATOR, RIGHT_WHEEL_BODY, RIGHT_WHEEL_JOINT, ROOT_JOINT, WHEEL_GEOMS,
    RobotConfig,
)


def ramp(target: float, previous: float, limit: float, max_acc: float, dt: float) -> float:
    """Clamp ``target`` to [-limit, limit], then step from ``previous`` by at most max_acc * dt.

    The clamps are min(max(x, -a), a) spelled out (it runs at every control tick)."""
    goal = -limit if -limit > target else target
    if limit < goal:
        goal = limit
    step = max_acc * dt
    change = goal - previous
    if -step > change:
        change = -step
    if step < change:
        change = step
    return previous + change


def simulated_geometry(model: mujoco.MjModel) -> DiffDriveGeometry:
    """The true wheel radius and separation of the compiled model (m)."""
    radius = float(model.geom(WHEEL_GEOMS[0]).size[0])
    left, right = model.body(LEFT_WHEEL_BODY).pos, model.body(RIGHT_WHEEL_BODY).pos
    return DiffDriveGeometry(radius, float(abs(left[1] - right[1])))


class VelocityRamp:
    """The MuJoCo-free part of the base controller: command intake, timeout, limits, ramps.

    ``cfg`` is a resolved RobotConfig; times are sim seconds.
    """

    def __init__(self, cfg: RobotConfig, t: float):
        self._timeout = cfg.cmd_timeout
        lim = cfg.limits
        self._max_v, self._max_acc_v, self._max_w, self._max_acc_w = lim.max_v, lim.max_acc_v, lim.max_w, lim.max_acc_w
        self._command_v = self._command_w = 0.0
        self._command_time = -math.inf
        self._v = self._w = 0.0  # the applied command
        self._applied: Command | None = None
        self._last_step = t
        self.rejected = 0
        """How many non-finite commands were replaced by zero."""

    @property
    def applied(self) -> Command:
        """The clamped, ramped command of the latest cycle."""
        if self._applied is None:
            self._applied = Command(self._v, self._w)
        return self._applied

    def command(self, cmd: Command, t: float) -> None:
        """Take a velocity command arriving at ``t``; non-finite ones count as zero."""
        v, w = cmd.v, cmd.w
        if not (math.isfinite(v) and math.isfinite(w)):
            self.rejected += 1
            v = w = 0.0
        self._command_v, self._command_w, self._command_time = v, w, t

    def step(self, t: float) -> Command:
        """One controller cycle at ``t``: the new applied command."""
        self.step_rates(t)
        return self.applied

    def step_rates(self, t: float) -> tuple[float, float]:
        """``step`` as the (v m/s, w rad/s) of the new applied command."""
        dt = t - self._last_step
        if dt < 0:
            raise ValueError(f"control_step time went back from {self._last_step} to {t}")
        self._last_step = t
        if t - self._command_time <= self._timeout:  # fresh
            v, w = self._command_v, self._command_w
        else:
            v = w = 0.0
        self._v = v = ramp(v, self._v, self._max_v, self._max_acc_v, dt)
        self._w = w = ramp(w, self._w, self._max_w, self._max_acc_w, dt)
        self._applied = None
        return v, w


class DingoBase:
    """One Dingo-D in a compiled world; ``cfg`` must be the resolved config it was built from."""

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, cfg: RobotConfig):
        self._data = data
        root = model.joint(ROOT_JOINT)
        self._qpos, self._qvel = int(root.qposadr[0]), int(root.dofadr[0])
        self._wheel_qpos = np.array([model.joint(LEFT_WHEEL_JOINT).qposadr[0],
                                     model.joint(RIGHT_WHEEL_JOINT).qposadr[0]])
        self._actuators = np.array([model.actuator(LEFT_WHEEL_ACTUATOR).id,
                                    model.actuator(RIGHT_WHEEL_ACTUATOR).id])
        chassis = model.geom(CHASSIS_GEOM)
        sx, sy = chassis.size[:2]
        self._footprint = np.array([[sx, sy], [-sx, sy], [-sx, -sy], [sx, -sy]]) + chassis.pos[:2]
        true = simulated_geometry(model)
        error = cfg.odometry
        self._nominal = DiffDriveGeometry(true.radius * (1 + error.wheel_radius_error),
                                          true.separation * (1 + error.wheel_separation_error))
        self._odometry = WheelOdometry(self._nominal, *self._wheel_angles(), stamp=data.time)
        self._ramp = VelocityRamp(cfg, data.time)

    def command(self, cmd: Command, t: float) -> None:
        """Take a velocity command arriving at sim time ``t`` (s); non-finite ones count as zero."""
        self._ramp.command(cmd, t)

    def control_step(self, t: float) -> None:
        """Run one controller cycle at sim time ``t`` (s): odometry, limits, wheel servo targets."""
        applied = self._ramp.step(t)
        self._odometry.update(*self._wheel_angles(), stamp=t)
        self._data.ctrl[self._actuators] = self._nominal.wheel_speeds(applied.v, applied.w)

    @property
    def applied_command(self) -> Command:
        """The clamped, ramped command the wheels are now servoing to."""
        return self._ramp.applied

    @property
    def rejected_commands(self) -> int:
        """How many non-finite commands were replaced by zero."""
        return self._ramp.rejected

    def odometry(self) -> Odometry:
        """Wheel odometry of the latest control step (odom frame = start pose), stamped then."""
        return self._odometry.latest

    def ground_truth(self) -> tuple[Pose2D, float, float]:
        """World pose of base_link, its forward speed (m/s) and yaw rate (rad/s)."""
        x, y, _ = self.base_link_position_3d()
        rot = self._rotation()
        linear = self._data.qvel[self._qvel:self._qvel + 3]
        angular_local = self._data.qvel[self._qvel + 3:self._qvel + 6]
        yaw = math.atan2(rot[1, 0], rot[0, 0])
        return Pose2D(float(x), float(y), yaw), float(linear @ rot[:, 0]), float((rot @ angular_local)[2])

    def base_link_position_3d(self) -> np.ndarray:
        """(3,) world position of base_link (m)."""
        return self._data.qpos[self._qpos:self._qpos + 3].copy()

    def footprint_polygon(self, pose: Pose2D | None = None) -> np.ndarray:
        """(4, 2) world xy corners (m) of the chassis footprint at ``pose`` (default: now),
        counter-clockwise."""
        if pose is None:
            pose, _, _ = self.ground_truth()
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        return self._footprint @ np.array([[c, s], [-s, c]]) + [pose.x, pose.y]

    def _rotation(self) -> np.ndarray:
        mat = np.empty(9)
        mujoco.mju_quat2Mat(mat, self._data.qpos[self._qpos + 3:self._qpos + 7])
        return mat.reshape(3, 3)

    def _wheel_angles(self) -> tuple[float, float]:
        left, right = self._data.qpos[self._wheel_qpos]
        return float(left), float(right)
