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
from sim.humans.config import ApproachRobot, PersonConfig, SpeedEvent, Turn, WalkTo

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


_WALK_TO, _APPROACH, _TURN, _WAIT = range(4)
"""Step kinds (walks first: kind <= _APPROACH walks)."""


class MotionModel:
    """Deterministic integrator of a resolved ``PersonConfig``'s path and speed events.

    Scalar floats and per-step tables (no numpy, no isinstance in the sub-step loop:
    it runs at every control tick of every person, and the kinematic world needs it
    fast).
    """

    def __init__(self, cfg: PersonConfig):
        path = cfg.path
        self._n = len(path)
        self._loop = cfg.loop
        self._kind = [_WALK_TO if isinstance(s, WalkTo) else _APPROACH if isinstance(s, ApproachRobot)
                      else _TURN if isinstance(s, Turn) else _WAIT for s in path]
        # WalkTo: goal (x, y); ApproachRobot: stopping distance; Turn: heading; Wait: seconds
        self._param = [tuple(map(float, s.to)) if k == _WALK_TO else float(s.approach_robot) if k == _APPROACH
                       else float(s.turn) if k == _TURN else float(s.wait) for s, k in zip(path, self._kind)]
        self._cruise = [float(s.speed) if k <= _APPROACH else 0.0 for s, k in zip(path, self._kind)]
        # brake to stop at the goal: approaching the robot, or no walk follows
        self._brake = []
        for i, k in enumerate(self._kind):
            following = i + 1 if i + 1 < self._n else (0 if self._loop else None)
            self._brake.append(k == _APPROACH or following is None or self._kind[following] > _APPROACH)
        self._scale = float(cfg.speed_scale)
        self._speed_events = sorted(
            ((float(e.at), float(e.speed_scale)) for e in cfg.events
             if isinstance(e, SpeedEvent)), key=lambda e: e[0])
        self._next_event = 0
        self._factor = self._scale
        self._x, self._y = float(cfg.start.x), float(cfg.start.y)
        self._yaw = _wrap(float(cfg.start.yaw))
        self._speed = 0.0
        self._vx = self._vy = 0.0
        self._t = 0.0
        self._index = 0 if path else None
        self._waited = 0.0
        self._state = self._make_state()

    @property
    def step_index(self) -> int | None:
        """Index of the current path step, None once the path is finished."""
        return self._index

    @property
    def state(self) -> MotionState:
        return self._state

    def _make_state(self) -> MotionState:
        return MotionState(self._x, self._y, self._yaw, math.hypot(self._vx, self._vy), self._vx, self._vy)

    def advance(self, t: float, robot_xy) -> MotionState:
        """Integrate up to episode time ``t`` (s, non-decreasing) with the robot at
        ``robot_xy`` ((2,) m, world) and return the new state."""
        if t < self._t - 1e-9:
            raise ValueError(f"time went backwards: {t} < {self._t}")
        n = max(0, math.ceil((t - self._t) / MAX_DT - 1e-9))
        if n:
            rx, ry = float(robot_xy[0]), float(robot_xy[1])
            for _ in range(n):
                h = min(MAX_DT, t - self._t)
                if self._index is not None or self._speed or self._vx or self._vy:  # else: at rest for good
                    self._substep(h, rx, ry)
                self._t += h
            self._state = self._make_state()
        self._t = max(self._t, t)
        return self._state

    def _substep(self, h: float, rx: float, ry: float) -> None:
        for _ in range(self._n + 1):  # instantaneous steps finish in place
            if self._index is None or not self._step_done(self._index, rx, ry):
                break
            self._index += 1
            if self._index >= self._n:
                self._index = 0 if self._loop else None
            self._waited = 0.0
        index = self._index
        kind = _WAIT if index is None else self._kind[index]
        if kind <= _APPROACH:
            self._walk(index, kind, h, rx, ry)
            return
        self._speed = max(0.0, self._speed - ACCEL * h)  # standing: no goal to move to
        self._vx = self._vy = 0.0
        if index is None:
            return
        if kind == _TURN:
            self._turn_toward(self._param[index], h)
        else:
            self._waited += h

    def _step_done(self, index: int, rx: float, ry: float) -> bool:
        kind, param = self._kind[index], self._param[index]
        if kind == _WALK_TO:
            return math.hypot(param[0] - self._x, param[1] - self._y) <= ARRIVED
        if kind == _APPROACH:
            return math.hypot(rx - self._x, ry - self._y) <= param + ARRIVED
        if kind == _TURN:
            return abs(_wrap(param - self._yaw)) <= ALIGNED
        return self._waited >= param - 1e-9

    def _walk(self, index: int, kind: int, h: float, rx: float, ry: float) -> None:
        events = self._speed_events
        while self._next_event < len(events) and events[self._next_event][0] <= self._t:
            self._factor = self._scale * events[self._next_event][1]
            self._next_event += 1
        goal_x, goal_y = self._param[index] if kind == _WALK_TO else (rx, ry)
        dx, dy = goal_x - self._x, goal_y - self._y
        distance = math.hypot(dx, dy)
        remaining = distance if kind == _WALK_TO else distance - self._param[index]
        ux, uy = (dx / distance, dy / distance) if distance > 0 else (0.0, 0.0)
        heading = math.atan2(uy, ux)
        self._turn_toward(heading, h)
        target = self._cruise[index] * self._factor * max(0.0, math.cos(_wrap(heading - self._yaw)))
        if self._brake[index]:
            target = min(target, math.sqrt(2.0 * ACCEL * max(0.0, remaining)))
        speed = min(max(target, self._speed - ACCEL * h), self._speed + ACCEL * h)
        self._speed = speed
        travel = min(speed * h, max(0.0, remaining))
        self._x += travel * ux
        self._y += travel * uy
        self._vx, self._vy = (travel / h) * ux, (travel / h) * uy

    def _turn_toward(self, heading: float, h: float) -> None:
        error = _wrap(heading - self._yaw)
        self._yaw = _wrap(self._yaw + min(max(error, -YAW_RATE * h), YAW_RATE * h))


def path_points(cfg: PersonConfig) -> np.ndarray:
    """(K, 2) start position followed by the ``to`` waypoints (m, world)."""
    points = [(float(cfg.start.x), float(cfg.start.y))]
    points += [tuple(map(float, s.to)) for s in cfg.path if isinstance(s, WalkTo)]
    return np.array(points)
