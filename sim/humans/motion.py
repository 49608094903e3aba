"""Scripted planar motion of a person, independent of MuJoCo.

The person steers her world velocity toward a desired one, changing it by at most
``ACCEL`` per second (so speed, direction and stops are all bounded like a walker's).
The desired velocity points at her current goal (a waypoint or the robot) at the
step's cruise speed times the speed factor, scaled down by cos(heading error) so she
starts walking while still turning (and stands while the goal is more than 90 deg
off). She brakes to stop exactly on a waypoint that is followed by a wait, a turn or
the end of the path. A waypoint followed by more walking is a corner she rounds: she
slows to the speed whose turning radius (speed^2 / ACCEL) keeps her path within
``CORNER_CUT`` of the waypoint (less where the arena leaves less room, ``corner_cuts``), and heads for the next goal once she is that radius
times tan(turn / 2) from it (a U-turn: she stops on it, turns and sets off). The
heading turns toward the goal (or the commanded heading) at most at ``YAW_RATE``.
Integration runs in sub-steps of at most ``MAX_DT``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from mpf.types import Pose2D
from sim.humans.config import ApproachRobot, PersonConfig, SpeedEvent, Step, Turn, WalkTo

YAW_RATE = 2.0    # rad/s
ACCEL = 1.5       # m/s^2, both speeding up and braking
MAX_DT = 0.02     # s
ARRIVED = 1e-3    # m
ALIGNED = 1e-3    # rad
CORNER_CUT = 0.15  # m, the farthest her rounded path passes from a corner waypoint
BRAKE = 0.9       # share of ACCEL she plans her stops with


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

    def __init__(self, cfg: PersonConfig, corner_cuts: Sequence[float] | None = None):
        """``corner_cuts``: per path step, the farthest (m) her path may pass from that
        step's waypoint when she rounds it (default CORNER_CUT for every step)."""
        path = cfg.path
        self._n = len(path)
        self._loop = cfg.loop
        self._kind = [_WALK_TO if isinstance(s, WalkTo) else _APPROACH if isinstance(s, ApproachRobot)
                      else _TURN if isinstance(s, Turn) else _WAIT for s in path]
        # WalkTo: goal (x, y); ApproachRobot: stopping distance; Turn: heading; Wait: seconds
        self._param = [tuple(map(float, s.to)) if k == _WALK_TO else float(s.approach_robot) if k == _APPROACH
                       else float(s.turn) if k == _TURN else float(s.wait) for s, k in zip(path, self._kind)]
        self._cruise = [float(s.speed) if k <= _APPROACH else 0.0 for s, k in zip(path, self._kind)]
        self._corner_into = corner_into(path, cfg.loop)
        self._cut = [CORNER_CUT] * self._n if corner_cuts is None else [float(c) for c in corner_cuts]
        if len(self._cut) != self._n:
            raise ValueError(f"{len(self._cut)} corner cuts for a path of {self._n} steps")
        self._scale = float(cfg.speed_scale)
        self._speed_events = sorted(
            ((float(e.at), float(e.speed_scale)) for e in cfg.events
             if isinstance(e, SpeedEvent)), key=lambda e: e[0])
        self._next_event = 0
        self._next_event_at = self._speed_events[0][0] if self._speed_events else math.inf
        self._factor = self._scale
        self._x, self._y = float(cfg.start.x), float(cfg.start.y)
        self._yaw = _wrap(float(cfg.start.yaw))
        self._vx = self._vy = 0.0
        self._turn = (0.0, math.inf)  # corner_turn of the current corner, set by _step_done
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
        if self._index is None and not (self._vx or self._vy):  # at rest for good
            if t > now:
                self._t = t
            return
        n = math.ceil((t - now) / MAX_DT - 1e-9)
        if n > 0:
            for _ in range(n):
                h = min(MAX_DT, t - now)
                if self._index is not None or self._vx or self._vy:  # else: at rest for good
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
        self._vx = self._vy = 0.0  # standing (she arrived braked to at most ACCEL * h)
        if index is None:
            return
        if kind == _TURN:
            self._yaw = self._turned(self._param[index], YAW_RATE * h)
        else:
            self._waited += h

    def _step_done(self, index: int, rx: float, ry: float) -> bool:
        kind, param = self._kind[index], self._param[index]
        if kind == _WALK_TO:
            remaining = math.hypot(param[0] - self._x, param[1] - self._y)
            if self._corner_into[index] is None:
                return self._stopped(remaining)
            if remaining <= ARRIVED:
                return True
            self._turn = tan_half, radius = self._corner(index, rx, ry)
            speed = math.hypot(self._vx, self._vy)
            reach = speed * speed / ACCEL
            turn_at = (reach if reach < radius else radius) * tan_half if tan_half else 0.0
            return remaining <= turn_at + speed * MAX_DT  # or she would pass it this sub-step
        if kind == _APPROACH:
            return self._stopped(math.hypot(rx - self._x, ry - self._y) - param)
        if kind == _TURN:
            return abs(_wrap(param - self._yaw)) <= ALIGNED
        return self._waited >= param - 1e-9

    def _stopped(self, remaining: float) -> bool:
        """Whether she has stopped on a goal ``remaining`` m ahead: within ARRIVED of it and
        braked to at most one sub-step's change of speed."""
        return remaining <= ARRIVED and math.hypot(self._vx, self._vy) <= ACCEL * MAX_DT + 1e-9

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
        cruise = self._cruise[index] * self._factor
        target = cruise * (alignment if alignment > 0.0 else 0.0)
        moving = math.hypot(self._vx, self._vy)
        if target < moving:  # walking, she turns on her way; only from a stand does she turn first
            target = moving if moving < cruise else cruise
        step = ACCEL * h  # the most her velocity changes in this sub-step (m/s)
        following = self._corner_into[index] if kind == _WALK_TO else None
        if following is None:  # brake to stop on the goal: the speed she can shed in whole sub-steps
            brake = BRAKE * step  # a little under her most, so the last sub-step can land on it
            limit = math.sqrt(0.25 * brake * brake + 2.0 * BRAKE * ACCEL * remaining) - 0.5 * brake
        else:
            tan_half, radius = self._turn  # _step_done's, for this step at this position
            limit = math.inf if not tan_half else math.sqrt(
                0.25 * step * step + ACCEL * radius
                + 2.0 * ACCEL * (remaining - radius * tan_half if remaining > radius * tan_half else 0.0)) - 0.5 * step
        if limit < target:
            target = limit
        vx, vy = self._steered(target * ux, target * uy, moving, step)
        if following is None and math.hypot(vx, vy) * h >= remaining:  # lands on her goal
            vx, vy = remaining / h * ux, remaining / h * uy
        self._x = x + vx * h
        self._y = y + vy * h
        self._vx, self._vy = vx, vy

    def _steered(self, wx: float, wy: float, moving: float, step: float) -> tuple[float, float]:
        """Her velocity (m/s) changed toward the wanted (wx, wy) by at most ``step`` (m/s),
        from her current one of speed ``moving``: turning first (on a circle of radius
        moving^2 / ACCEL when the change is the most), then speeding up or braking with
        what the step leaves; straight toward it from under one step's speed."""
        vx, vy = self._vx, self._vy
        if moving <= step:
            dvx, dvy = wx - vx, wy - vy
            change = math.hypot(dvx, dvy)
            if change > step:
                dvx, dvy = dvx * step / change, dvy * step / change
            return vx + dvx, vy + dvy
        wanted = math.hypot(wx, wy)
        gap = math.atan2(vx * wy - vy * wx, vx * wx + vy * wy) if wanted > 0.0 else 0.0
        turn = gap if gap >= 0.0 else -gap  # min(|gap|, step / moving), spelled out
        if step / moving < turn:
            turn = step / moving
        spare = step * step - (moving * turn) ** 2
        spare = math.sqrt(spare) if spare > 0.0 else 0.0
        speed = wanted if wanted > moving - spare else moving - spare  # wanted, clamped
        if moving + spare < speed:
            speed = moving + spare
        turn = turn if gap >= 0.0 else -turn
        c, s = math.cos(turn), math.sin(turn)
        return (vx * c - vy * s) * speed / moving, (vx * s + vy * c) * speed / moving

    def _corner(self, index: int, rx: float, ry: float) -> tuple[float, float]:
        """``corner_turn`` at step ``index``'s waypoint, from her position into the walk after
        it (toward the robot at (rx, ry) when that walk approaches it)."""
        wx, wy = self._param[index]
        following = self._corner_into[index]
        nx, ny = self._param[following] if self._kind[following] == _WALK_TO else (rx, ry)
        return corner_turn(wx - self._x, wy - self._y, nx - wx, ny - wy, self._cut[index])

    def _turned(self, heading: float, step: float) -> float:
        """The yaw turned toward ``heading`` by at most ``step`` (rad)."""
        yaw = self._yaw
        turn = (heading - yaw + PI) % TWO_PI - PI  # _wrap(heading - yaw), clamped to [-step, step]
        if -step > turn:
            turn = -step
        if step < turn:
            turn = step
        return (yaw + turn + PI) % TWO_PI - PI


def corner_into(path: tuple[Step, ...], loop: bool) -> list[int | None]:
    """Per step of a person's ``path`` (restarted after its end when ``loop``), the index of
    the walk its waypoint is a corner into, or None where she stops on her goal (a step that
    is no WalkTo, one that no walk follows, or the path's end)."""
    walks = (WalkTo, ApproachRobot)
    corners: list[int | None] = []
    for i, step in enumerate(path):
        following = i + 1 if i + 1 < len(path) else (0 if loop else None)
        walks_on = isinstance(step, WalkTo) and following is not None and isinstance(path[following], walks)
        corners.append(following if walks_on else None)
    return corners


def corner_turn(ax: float, ay: float, bx: float, by: float, cut: float = CORNER_CUT) -> tuple[float, float]:
    """(tan(turn / 2), largest turning radius (m)) of a corner walked in along (ax, ay) and
    out along (bx, by) (m; the out leg's length counts): the radius keeps the rounded path
    within ``cut`` (m) of the corner and starts the turn at most halfway along the out leg;
    (0, inf) straight on, (0, 0) a U-turn (she stops on the corner)."""
    into, on = math.hypot(ax, ay), math.hypot(bx, by)
    if into <= ARRIVED or on <= ARRIVED:
        return 0.0, math.inf
    cos_turn = (ax * bx + ay * by) / (into * on)
    if cos_turn >= 1.0 - 1e-12:
        return 0.0, math.inf
    if cos_turn <= -1.0 + 1e-12:
        return 0.0, 0.0
    tan_half = math.sqrt((1.0 - cos_turn) / (1.0 + cos_turn))
    cos_half = math.sqrt(0.5 * (1.0 + cos_turn))
    radius = cut * cos_half / (1.0 - cos_half)
    return tan_half, min(radius, 0.5 * on / tan_half)


def corner_arc(before: np.ndarray, corner: np.ndarray, after: np.ndarray, speed: float,
               cut: float = CORNER_CUT, points: int = 8) -> np.ndarray:
    """(points, 2) points (m) of her rounded path at the ``corner`` waypoint between the legs
    from ``before`` and on to ``after``, walked at up to ``speed`` (m/s): the circle of
    radius min(speed^2 / ACCEL, corner_turn's radius) tangent to both legs, from where it
    leaves the first to where it rejoins the second (the corner itself when she goes
    straight on or stops on it)."""
    into, out = corner - before, after - corner
    tan_half, radius = corner_turn(*into, *out, cut)
    radius = min(radius, speed * speed / ACCEL)
    if not tan_half or not radius:
        return corner[None, :]
    u_in, u_out = into / np.hypot(*into), out / np.hypot(*out)
    reach = min(radius * tan_half, float(np.hypot(*into)))
    radius = reach / tan_half
    side = 1.0 if u_in[0] * u_out[1] - u_in[1] * u_out[0] > 0.0 else -1.0  # +1: a left turn
    leaves = corner - reach * u_in
    centre = leaves + radius * side * np.array([-u_in[1], u_in[0]])
    start = math.atan2(leaves[1] - centre[1], leaves[0] - centre[0])
    sweep = side * math.acos(max(min(float(u_in @ u_out), 1.0), -1.0))
    angles = start + sweep * np.linspace(0.0, 1.0, points)
    return centre + radius * np.column_stack([np.cos(angles), np.sin(angles)])


def path_points(cfg: PersonConfig) -> np.ndarray:
    """(K, 2) start position followed by the ``to`` waypoints (m, world)."""
    points = [(float(cfg.start.x), float(cfg.start.y))]
    points += [tuple(map(float, s.to)) for s in cfg.path if isinstance(s, WalkTo)]
    return np.array(points)
