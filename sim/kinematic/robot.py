"""The kinematic Dingo-D: the simulated base's controller logic on an exact unicycle.

Between control ticks the wheel speed targets are constant, so the true body rates
(v, w) are constant and the point midway between the wheels moves on an exact arc.
The wheels follow their targets instantly and never slip: odometry (WheelOdometry on
the wheel angles, nominal geometry) drifts only through the configured calibration
error, and the MuJoCo world's residual effects (servo lag, slip, caster) are absent.
Its geometry (wheels, collision footprint) is read from the same MJCF model.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from mpf.types import Command, Odometry, Pose2D
from sim.base_controller import VelocityRamp, simulated_geometry
from sim.kinematic.geometry import Prism
from sim.odometry import DiffDriveGeometry, WheelOdometry
from sim.robot import BASE_LINK_BODY, LEFT_WHEEL_BODY, RobotConfig, StartPose, add_dingo

COLLISION_GROUP = 3


@dataclass(frozen=True)
class RobotGeometry:
    """Wheel geometry (true), axle x in base_link (m) and collision prisms in base_link."""

    wheels: DiffDriveGeometry
    axle_x: float
    prisms: tuple[Prism, ...]

    @property
    def bound(self) -> float:
        """Radius (m) about base_link that holds every prism."""
        return max(p.bound for p in self.prisms)


@functools.lru_cache(maxsize=16)
def robot_geometry(camera_height: float, camera_pitch: float) -> RobotGeometry:
    """Compile the Dingo alone (no stepping) and read its geometry; the riser length
    depends on the camera mount, nothing else on the config."""
    spec = mujoco.MjSpec()
    add_dingo(spec, RobotConfig(start=StartPose(), camera_height=camera_height, camera_pitch=camera_pitch))
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    base = model.body(BASE_LINK_BODY).id
    prisms = []
    for g in range(model.ngeom):
        if model.geom_group[g] != COLLISION_GROUP or model.body_rootid[model.geom_bodyid[g]] != base:
            continue
        size = model.geom_size[g]
        kind = model.geom_type[g]
        if kind == mujoco.mjtGeom.mjGEOM_BOX:
            extent = size
        elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            extent = np.full(3, size[0])
        elif kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
            extent = np.array([size[0], size[0], size[1]])
        else:
            raise TypeError(f"robot collision geom {model.geom(g).name} of type {kind} has no prism")
        half = np.abs(data.geom_xmat[g].reshape(3, 3)) @ extent  # world-aligned bounding box
        x, y, z = data.geom_xpos[g]
        prisms.append(Prism(float(x), float(y), float(half[0]), float(half[1]),
                            float(z - half[2]), float(z + half[2])))
    axle_x = float(model.body(LEFT_WHEEL_BODY).pos[0])
    return RobotGeometry(simulated_geometry(model), axle_x, tuple(prisms))


class KinematicBase:
    """The DingoBase interface (command, control_step, odometry, ground truth) without
    MuJoCo. ``cfg`` must be resolved; ``move`` advances the pose between ticks."""

    def __init__(self, cfg: RobotConfig, geometry: RobotGeometry, t: float = 0.0):
        self.geometry = geometry
        self._ramp = VelocityRamp(cfg, t)
        true = geometry.wheels
        error = cfg.odometry
        self._true = true
        self._nominal = DiffDriveGeometry(true.radius * (1 + error.wheel_radius_error),
                                          true.separation * (1 + error.wheel_separation_error))
        self._odometry = WheelOdometry(self._nominal, 0.0, 0.0, stamp=t)
        self._axle = geometry.axle_x
        yaw = math.remainder(float(cfg.start.yaw), 2 * math.pi)
        self._yaw = yaw
        self._x = float(cfg.start.x) + self._axle * math.cos(yaw)  # axle midpoint (m, world)
        self._y = float(cfg.start.y) + self._axle * math.sin(yaw)
        self._base = self.base_pose_of((self._x, self._y, yaw))
        self._left = self._right = 0.0          # wheel angles (rad)
        self._rate_left = self._rate_right = 0.0  # wheel speeds (rad/s)
        self._v = self._w = 0.0                 # true body rates of the current interval
        self._moving = True                     # False while an obstacle blocks the base

    # ---- DingoBase interface ----

    def command(self, cmd: Command, t: float) -> None:
        """Take a velocity command arriving at sim time ``t`` (s); non-finite ones count as zero."""
        self._ramp.command(cmd, t)

    def control_step(self, t: float) -> None:
        """One controller cycle at ``t`` (s): odometry, limits, new wheel speeds."""
        v, w = self._ramp.step_rates(t)
        self._odometry.advance(self._left, self._right, t)
        self._rate_left, self._rate_right = left, right = self._nominal.wheel_speeds(v, w)
        self._v, self._w = self._true.body_motion(left, right)

    @property
    def applied_command(self) -> Command:
        return self._ramp.applied

    @property
    def rejected_commands(self) -> int:
        return self._ramp.rejected

    def odometry(self) -> Odometry:
        """Wheel odometry of the latest control step (odom frame = start pose)."""
        return self._odometry.latest

    def ground_truth(self) -> tuple[Pose2D, float, float]:
        """World pose of base_link, its forward speed (m/s) and yaw rate (rad/s)."""
        x, y, yaw = self.base_pose()
        if not self._moving:
            return Pose2D(x, y, yaw), 0.0, 0.0
        return Pose2D(x, y, yaw), self._v, self._w

    # ---- kinematics ----

    @property
    def rates(self) -> tuple[float, float]:
        """True body (v m/s, w rad/s) of the current interval, unblocked."""
        return self._v, self._w

    def base_pose(self) -> tuple[float, float, float]:
        """(x m, y m, yaw rad in [-pi, pi]) of base_link in the world."""
        return self._base

    def pose_after(self, dt: float) -> tuple[float, float, float]:
        """Axle-midpoint (x, y, yaw, not wrapped) after ``dt`` s on the current arc."""
        v, w, yaw = self._v, self._w, self._yaw
        turn = w * dt
        if abs(turn) < 1e-9:
            mid = yaw + 0.5 * turn
            return self._x + v * dt * math.cos(mid), self._y + v * dt * math.sin(mid), yaw + turn
        radius = v / w
        return (self._x + radius * (math.sin(yaw + turn) - math.sin(yaw)),
                self._y - radius * (math.cos(yaw + turn) - math.cos(yaw)), yaw + turn)

    def base_pose_of(self, axle_pose: tuple[float, float, float]) -> tuple[float, float, float]:
        """base_link (x, y, yaw) of an axle-midpoint pose."""
        x, y, yaw = axle_pose
        return x - self._axle * math.cos(yaw), y - self._axle * math.sin(yaw), yaw

    def move(self, dt: float, axle_pose: tuple[float, float, float], share: float = 1.0,
             base_pose: tuple[float, float, float] | None = None) -> None:
        """Finish an interval of ``dt`` s at ``axle_pose``: pose_after(dt), or when an
        obstacle blocks the base, pose_after(share * dt) (the wheels then stall there,
        as the simulated wheels' torque limit makes them do against a wall).
        ``base_pose``: base_pose_of(axle_pose) when the caller has it."""
        x, y, unwrapped = axle_pose
        yaw = math.remainder(unwrapped, 2 * math.pi)
        self._x, self._y, self._yaw = x, y, yaw
        self._base = base_pose if base_pose is not None and yaw == unwrapped else self.base_pose_of((x, y, yaw))
        self._left += self._rate_left * dt * share
        self._right += self._rate_right * dt * share
        self._moving = share == 1.0
