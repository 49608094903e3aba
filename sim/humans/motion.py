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


def planar_state(x: float, y: float, yaw: float, vx: float, vy: float) -> MotionState:
    """The MotionState at (x, y) (m) heading ``yaw`` (rad) moving at (vx, vy) (m/s)."""
    return MotionState(x, y, yaw, math.hypot(vx, vy), vx, vy)


PI = math.pi
TWO_PI = 2.0 * math.pi


def _wrap(angle: float) -> float:
    return (angle + PI) % TWO_PI - PI


_WALK_TO, _APPROACH, _TURN, _WAIT = range(4)
"""Step kinds (walks first: kind <= _APPROACH walks)."""


class PlanarMotion:
    """The accessors of a person's planar motion from its fields ``_x, _y`` (m), ``_vx,
    _vy`` (m/s) and the heading ``_heading_now()`` (rad); ``state`` is built on demand and
    kept until a subclass clears ``_state``."""

    _state: MotionState | None

    def _heading_now(self) -> float:
        raise NotImplementedError

    @property
    def state(self) -> MotionState:
        if self._state is None:
            self._state = planar_state(self._x, self._y, self._heading_now(), self._vx, self._vy)
        return self._state

    @property
    def position(self) -> tuple[float, float]:
        """(x, y) world position (m), as in ``state``."""
        return self._x, self._y

    @property
    def velocity(self) -> tuple[float, float]:
        """(vx, vy) world velocity (m/s), as in ``state``."""
        return self._vx, self._vy


class MotionModel(PlanarMotion):
    """Deterministic integrator of a resolved ``PersonConfig``'s path and speed events.

    Scalar floats and per-step tables (no numpy, no isinstance, no allocation in the
    sub-step loop: it runs at every control tick of every person, and the kinematic
    world needs it fast). The MotionState is built on demand. In the sub-step the
    clamps min(max(a, lo), hi) and _wrap are spelled out inline (same operations,
    hence the same floats, without the calls).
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
        self._next_event_at = self._speed_events[0][0] if self._speed_events else math.inf
        self._factor = self._scale
        self._x, self._y = float(cfg.start.x), float(cfg.start.y)
        self._yaw = _wrap(float(cfg.start.yaw))
        self._speed = 0.0
        self._vx = self._vy = 0.0
        self._t = 0.0
        self._index = 0 if path else None
        self._waited = 0.0
        self._state: MotionState | None = None

    @property
    def step_index(self) -> int | None:
        """Index of the current path step, None once the path is finished."""
        return self._index

    def _heading_now(self) -> float:
        return self._yaw

    def advance(self, t: float, robot_xy) -> MotionState:
        """Integrate up to episode time ``t`` (s, non-decreasing) with the robot at
        ``robot_xy`` ((2,) m, world) and return the new state."""
        self.integrate(t, float(robot_xy[0]), float(robot_xy[1]))
        return self.state

    def integrate(self, t: float, rx: float, ry: float) -> None:
        """``advance`` with the robot at (rx, ry) (m, world), without building the state."""
        now = self._t
        if t < now - 1e-9:
            raise ValueError(f"time went backwards: {t} < {now}")
        if self._index is None and not (self._speed or self._vx or self._vy):  # at rest for good
            if t > now:
                self._t = t
            return
        n = math.ceil((t - now) / MAX_DT - 1e-9)
        if n > 0:
            for _ in range(n):
                h = min(MAX_DT, t - now)
                if self._index is not None or self._speed or self._vx or self._vy:  # else: at rest for good
                    self._substep(h, rx, ry, now)
                now += h
            self._t = now
            self._state = None
        if t > now:
            self._t = t

    def _substep(self, h: float, rx: float, ry: float, now: float) -> None:
        """One sub-step of ``h`` s starting at time ``now`` (s)."""
        index = self._index
        finished = 0
        while index is not None and finished <= self._n and self._step_done(index, rx, ry):
            index += 1  # instantaneous steps finish in place
            if index >= self._n:
                index = 0 if self._loop else None
            self._index = index
            self._waited = 0.0
            finished += 1
        kind = _WAIT if index is None else self._kind[index]
        if kind <= _APPROACH:
            self._walk(index, kind, h, rx, ry, now)
            return
        speed = self._speed - ACCEL * h  # standing: no goal to move to
        self._speed = speed if speed > 0.0 else 0.0
        self._vx = self._vy = 0.0
        if index is None:
            return
        if kind == _TURN:
            self._yaw = self._turned(self._param[index], YAW_RATE * h)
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

    def _walk(self, index: int, kind: int, h: float, rx: float, ry: float, now: float) -> None:
        if self._next_event_at <= now:
            events = self._speed_events
            while self._next_event < len(events) and events[self._next_event][0] <= now:
                self._factor = self._scale * events[self._next_event][1]
                self._next_event += 1
            self._next_event_at = events[self._next_event][0] if self._next_event < len(events) else math.inf
        if kind == _WALK_TO:
            goal_x, goal_y = self._param[index]
        else:
            goal_x, goal_y = rx, ry
        x, y = self._x, self._y
        dx, dy = goal_x - x, goal_y - y
        distance = math.hypot(dx, dy)
        remaining = distance if kind == _WALK_TO else distance - self._param[index]
        if not remaining > 0.0:  # max(0.0, remaining)
            remaining = 0.0
        if distance > 0:
            ux, uy = dx / distance, dy / distance
        else:
            ux = uy = 0.0
        heading = math.atan2(uy, ux)
        self._yaw = yaw = self._turned(heading, YAW_RATE * h)
        alignment = math.cos((heading - yaw + PI) % TWO_PI - PI)  # cos(_wrap(heading - yaw))
        target = self._cruise[index] * self._factor * (alignment if alignment > 0.0 else 0.0)
        if self._brake[index]:
            stop = math.sqrt(2.0 * ACCEL * remaining)
            if stop < target:
                target = stop
        speed = self._speed
        slowest, fastest = speed - ACCEL * h, speed + ACCEL * h
        speed = slowest if slowest > target else target
        if fastest < speed:
            speed = fastest
        self._speed = speed
        travel = speed * h
        if remaining < travel:
            travel = remaining
        self._x = x + travel * ux
        self._y = y + travel * uy
        rate = travel / h
        self._vx, self._vy = rate * ux, rate * uy

    def _turned(self, heading: float, step: float) -> float:
        """The yaw turned toward ``heading`` by at most ``step`` (rad)."""
        yaw = self._yaw
        turn = (heading - yaw + PI) % TWO_PI - PI  # _wrap(heading - yaw), clamped to [-step, step]
        if -step > turn:
            turn = -step
        if step < turn:
            turn = step
        return (yaw + turn + PI) % TWO_PI - PI


def path_points(cfg: PersonConfig) -> np.ndarray:
    """(K, 2) start position followed by the ``to`` waypoints (m, world)."""
    points = [(float(cfg.start.x), float(cfg.start.y))]
    points += [tuple(map(float, s.to)) for s in cfg.path if isinstance(s, WalkTo)]
    return np.array(points)
