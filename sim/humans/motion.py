"""Scripted planar motion of a person, independent of MuJoCo.

The person moves toward its current goal (a waypoint or the robot) at a speed that
ramps at ``ACCEL`` toward the step's cruise speed times the speed factor, scaled down
by cos(heading error) so it starts walking while still turning (and stands while the
goal is more than 90 deg off); it brakes to stop exactly on a waypoint that is followed
by a wait, a turn or the end of the path, and passes through waypoints followed by
more walking. The heading turns toward the direction of travel (or the commanded
heading) at most at ``YAW_RATE``. Integration runs in sub-steps of at most ``MAX_DT``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mpf.types import Pose2D
from sim.humans.config import (ApproachRobot, PersonConfig, SpeedEvent, Step, Turn,
                               Wait, WalkTo)

YAW_RATE = 2.0    # rad/s
ACCEL = 1.5       # m/s^2, both speeding up and braking
MAX_DT = 0.02     # s
ARRIVED = 1e-3    # m
ALIGNED = 1e-3    # rad


@dataclass(frozen=True)
class MotionState:
    """Planar state: position (m), heading (rad), ground speed |v| (m/s) and world
    velocity (m/s)."""

    x: float
    y: float
    yaw: float
    speed: float
    vx: float
    vy: float

    @property
    def pose(self) -> Pose2D:
        return Pose2D(self.x, self.y, self.yaw)


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def _is_walk(step: Step | None) -> bool:
    return isinstance(step, (WalkTo, ApproachRobot))


class MotionModel:
    """Deterministic integrator of a resolved ``PersonConfig``'s path and speed events."""

    def __init__(self, cfg: PersonConfig):
        self._path = cfg.path
        self._loop = cfg.loop
        self._scale = float(cfg.speed_scale)
        self._speed_events = sorted(
            ((float(e.at), float(e.speed_scale)) for e in cfg.events
             if isinstance(e, SpeedEvent)), key=lambda e: e[0])
        self._pos = np.array([float(cfg.start.x), float(cfg.start.y)])
        self._yaw = _wrap(float(cfg.start.yaw))
        self._speed = 0.0
        self._vel = np.zeros(2)
        self._t = 0.0
        self._index = 0 if cfg.path else None
        self._waited = 0.0

    @property
    def step_index(self) -> int | None:
        """Index of the current path step, None once the path is finished."""
        return self._index

    @property
    def state(self) -> MotionState:
        return MotionState(float(self._pos[0]), float(self._pos[1]), self._yaw,
                           float(np.linalg.norm(self._vel)), float(self._vel[0]),
                           float(self._vel[1]))

    def advance(self, t: float, robot_xy) -> MotionState:
        """Integrate up to episode time ``t`` (s, non-decreasing) with the robot at
        ``robot_xy`` ((2,) m, world) and return the new state."""
        if t < self._t - 1e-9:
            raise ValueError(f"time went backwards: {t} < {self._t}")
        robot = np.asarray(robot_xy, dtype=float)
        n = max(0, math.ceil((t - self._t) / MAX_DT - 1e-9))
        for _ in range(n):
            h = min(MAX_DT, t - self._t)
            self._substep(h, robot)
            self._t += h
        self._t = max(self._t, t)
        return self.state

    def _factor(self) -> float:
        factor = self._scale
        for at, scale in self._speed_events:
            if at <= self._t:
                factor = self._scale * scale
        return factor

    def _next_step(self) -> Step | None:
        following = self._index + 1
        if following >= len(self._path):
            if not self._loop:
                return None
            following = 0
        return self._path[following]

    def _finish_step(self) -> None:
        self._index += 1
        if self._index >= len(self._path):
            self._index = 0 if self._loop else None
        self._waited = 0.0

    def _substep(self, h: float, robot: np.ndarray) -> None:
        for _ in range(len(self._path) + 1):  # instantaneous steps finish in place
            if self._index is None or not self._step_done(self._path[self._index], robot):
                break
            self._finish_step()
        step = None if self._index is None else self._path[self._index]
        if _is_walk(step):
            self._walk(step, h, robot)
            return
        self._speed = max(0.0, self._speed - ACCEL * h)  # standing: no goal to move to
        self._vel = np.zeros(2)
        if isinstance(step, Turn):
            self._turn_toward(step.turn, h)
        elif isinstance(step, Wait):
            self._waited += h

    def _step_done(self, step: Step, robot: np.ndarray) -> bool:
        if isinstance(step, WalkTo):
            return bool(np.linalg.norm(np.asarray(step.to) - self._pos) <= ARRIVED)
        if isinstance(step, ApproachRobot):
            return bool(np.linalg.norm(robot - self._pos) <= step.approach_robot + ARRIVED)
        if isinstance(step, Turn):
            return abs(_wrap(step.turn - self._yaw)) <= ALIGNED
        return self._waited >= float(step.wait) - 1e-9

    def _walk(self, step: WalkTo | ApproachRobot, h: float, robot: np.ndarray) -> None:
        goal = np.asarray(step.to, dtype=float) if isinstance(step, WalkTo) else robot
        offset = goal - self._pos
        distance = float(np.linalg.norm(offset))
        remaining = distance if isinstance(step, WalkTo) else distance - step.approach_robot
        direction = offset / distance if distance > 0 else np.zeros(2)
        heading = math.atan2(direction[1], direction[0])
        self._turn_toward(heading, h)
        target = step.speed * self._factor() * max(0.0, math.cos(_wrap(heading - self._yaw)))
        if isinstance(step, ApproachRobot) or not _is_walk(self._next_step()):
            target = min(target, math.sqrt(2.0 * ACCEL * max(0.0, remaining)))
        self._speed = float(np.clip(target, self._speed - ACCEL * h, self._speed + ACCEL * h))
        travel = min(self._speed * h, max(0.0, remaining))
        self._pos = self._pos + travel * direction
        self._vel = (travel / h) * direction

    def _turn_toward(self, heading: float, h: float) -> None:
        error = _wrap(heading - self._yaw)
        self._yaw = _wrap(self._yaw + float(np.clip(error, -YAW_RATE * h, YAW_RATE * h)))


def path_points(cfg: PersonConfig) -> np.ndarray:
    """(K, 2) start position followed by the ``to`` waypoints (m, world)."""
    points = [(float(cfg.start.x), float(cfg.start.y))]
    points += [tuple(map(float, s.to)) for s in cfg.path if isinstance(s, WalkTo)]
    return np.array(points)
