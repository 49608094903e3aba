"""KinematicWorld: the scenario's robot, people and arena without MuJoCo stepping.

The same timeline as the MuJoCo world under FrameClock: ``step(n)`` advances n physics
timesteps (one exact arc: the base's wheel speeds only change at control ticks),
``update_people`` runs every person's MotionModel to the current time, and
``touching`` reports contacts from 2-D geometry:

- people (moved by sim.humans.crowd, as in the MuJoCo world): the robot's collision prisms (chassis, riser, wheels, caster, from the MJCF)
  against each person's collision column (the cylinder or capsule sim.humans.build
  gives them), heights included;
- walls and furniture: the robot's prisms against the arena's obstacle columns (floor
  to top). An obstacle blocks the base: a move that would penetrate one stops where it
  first touches (bisection, BLOCK_TOLERANCE), and the base counts as touching it.
  People do not push the robot (the MuJoCo mocap people do; the env ends the episode
  on a person contact anyway).
"""
from __future__ import annotations

import dataclasses
import functools
import math

import mujoco
import numpy as np

from mpf.camera import CameraModel
from sim.arenas import ArenaConfig, ArenaLayout, Circle, LightingConfig, Rect, build_arena
from sim.humans.build import collision_radius
from sim.humans.crowd import Crowd
from sim.kinematic.geometry import Column, box_point_distance, boxes_overlap, prism_touches_column
from sim.kinematic.robot import KinematicBase, robot_geometry
from sim.robot import camera_mount
from sim.scenario import Scenario, check_geometry, corner_cuts

BLOCK_TOLERANCE = 1e-3
"""How close (m, along the blocked arc, about) a blocked base stops short of the obstacle."""
NEAR_REFRESH = 0.5
"""Obstacles within twice this (m) beyond the footprint's bound are listed with their
distance, again after the robot has moved this far; only those that the robot may
reach from where the list was made are tested."""


def person_column(person) -> Column:
    """Collision column of a resolved PersonConfig, as sim.humans.build adds it (the
    capsule of a mesh figure is centred at half the height; the gait's pelvis bob of a
    few mm is ignored)."""
    height, radius = float(person.height), collision_radius(person.body, float(person.shoulder_width))
    if person.body == "cylinder":
        return Column(radius, 0.0, height, capsule=False)
    return Column(radius, radius, height - radius, capsule=True)


@functools.lru_cache(maxsize=16)
def _layout(arena: ArenaConfig) -> ArenaLayout:
    return build_arena(mujoco.MjSpec(), arena)


CHECKED_LIMIT = 4096
_CHECKED: dict = {}
"""Scenario geometries (arena, robot start, people's starts and paths) check_geometry passed."""
_CUTS: dict = {}
"""The people's corner_cuts per geometry and walking speeds."""


def _arena_layout(scenario: Scenario, source: str) -> tuple[ArenaLayout, tuple[tuple[float, ...], ...]]:
    """The arena's walls and furniture (built into a throwaway spec once per arena: the
    lighting, which only rendering needs, is left at its default), with the scenario's
    start poses and waypoints checked against them as the MuJoCo world checks them, and
    the people's corner cuts in it."""
    arena = dataclasses.replace(scenario.arena, lighting=LightingConfig())
    layout = _layout(arena)
    start = scenario.robot.start
    key = (arena, start.x, start.y, tuple((p.start, p.path) for p in scenario.people))
    if key not in _CHECKED:
        check_geometry(scenario, layout, source)
        _remember(_CHECKED, key, True)
    cuts_key = (key, tuple((p.loop, p.speed_scale, p.events) for p in scenario.people))
    if cuts_key not in _CUTS:
        _remember(_CUTS, cuts_key, corner_cuts(scenario, layout))
    return layout, _CUTS[cuts_key]


def _remember(cache: dict, key, value) -> None:
    """``cache[key] = value``, the cache emptied first when it holds CHECKED_LIMIT entries
    (random start poses: keep the memory bounded)."""
    if len(cache) >= CHECKED_LIMIT:
        cache.clear()
    cache[key] = value


class KinematicPerson:
    """A person's motion (sim.humans.crowd) and collision column, without a body."""

    def __init__(self, cfg, motion):
        self.cfg = cfg
        self.column = person_column(cfg)
        self.motion = motion

    @property
    def state(self):
        """The MotionState of the last update."""
        return self.motion.state


class KinematicWorld:
    """Scenario ``scenario`` (resolved) as a kinematic world at time 0."""

    def __init__(self, scenario: Scenario, source: str, seed: int):
        del seed  # nothing random is drawn here (appearances only matter to rendering)
        self.scenario = scenario
        self.layout, cuts = _arena_layout(scenario, source)
        robot_cfg = scenario.robot
        self.robot = KinematicBase(robot_cfg, robot_geometry(float(robot_cfg.camera_height),
                                                             float(robot_cfg.camera_pitch)))
        self.crowd = Crowd(scenario.people, self.robot.geometry.bound, self.layout.obstacles, cuts)
        self.people = [KinematicPerson(p, m) for p, m in zip(scenario.people, self.crowd.motions)]
        self.target_index = [p.name for p in scenario.people].index(scenario.follow.target)
        self.camera = CameraModel(scenario.camera.intrinsics(), camera_mount(robot_cfg))
        self.timestep = float(scenario.physics.timestep)
        self._steps = 0
        self._prisms = self.robot.geometry.prisms
        self._bound = self.robot.geometry.bound
        self._motions = [p.motion for p in self.people]
        # broad phase of touching: (index, motion, column, squared reach (m^2) of its centre from base_link)
        self._bodies = [(i, p.motion, p.column, (self._bound + p.column.radius) ** 2)
                        for i, p in enumerate(self.people)]
        self._obstacles = _obstacle_table(self.layout, self._prisms)
        self._near: list = []
        self._nearest = math.inf  # smallest distance in _near (m)
        self._near_at = (math.inf, math.inf)
        self._obstacle_contact = False
        self.update_people()

    @property
    def time(self) -> float:
        return self._steps * self.timestep

    def step(self, n: int) -> None:
        """Advance ``n`` timesteps along the current arc, stopping at obstacles."""
        if n <= 0:
            return
        dt = n * self.timestep
        robot = self.robot
        end = robot.pose_after(dt)
        base = robot.base_pose_of(end)
        contact = self._hits_obstacle(base)
        # a base that already overlaps an obstacle (a start pose too close) may move out
        share = 1.0
        if contact and not self._hits_obstacle(robot.base_pose()):
            share = self._free_share(dt)
            end = robot.pose_after(share * dt)
            base = robot.base_pose_of(end)
        robot.move(dt, end, share, base)
        self._obstacle_contact = contact
        self._steps += n

    def update_people(self, visual: bool = True) -> None:
        """Move every person to her pose at the current time (scripted, or steered around
        the robot and the others: sim.humans.crowd). ``visual`` is World's: these people
        have no limbs to pose."""
        x, y, yaw = self.robot.base_pose()
        v = self.robot.rates[0]
        self.crowd.advance(self.time, x, y, v * math.cos(yaw), v * math.sin(yaw))

    def touching(self) -> tuple[set[int], bool]:
        """(indices of the people touching the robot, whether it touched a wall or
        furniture during the last step)."""
        x, y, yaw = self.robot.base_pose()
        people = set()
        for index, motion, column, reach2 in self._bodies:
            px, py = motion.position
            dx, dy = px - x, py - y
            if dx * dx + dy * dy >= reach2:
                continue
            c, s = math.cos(yaw), math.sin(yaw)
            lx, ly = c * dx + s * dy, -s * dx + c * dy
            if any(prism_touches_column(p, lx, ly, column) for p in self._prisms):
                people.add(index)
        return people, self._obstacle_contact

    def target_in_base(self) -> tuple[np.ndarray, np.ndarray]:
        """The target's true (2,) position (m) and (2,) velocity (m/s) in base_link now."""
        x, y, yaw = self.robot.base_pose()
        motion = self._motions[self.target_index]
        (px, py), (vx, vy) = motion.position, motion.velocity
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = px - x, py - y
        return (np.array([c * dx + s * dy, -s * dx + c * dy]),
                np.array([c * vx + s * vy, -s * vx + c * vy]))

    def people_xy(self) -> list[tuple[float, float]]:
        """World positions (x, y) of the people (m), P of them (indexable like World's
        (P, 2) array)."""
        return [m.position for m in self._motions]

    # ---- obstacles ----

    def _hits_obstacle(self, base: tuple[float, float, float]) -> bool:
        x, y, yaw = base
        moved = math.hypot(x - self._near_at[0], y - self._near_at[1])
        if moved > NEAR_REFRESH:
            self._near_at, moved = (x, y), 0.0
            reach = self._bound + 2 * NEAR_REFRESH
            self._near = [(_obstacle_distance(o[0], o[1], x, y), *o) for o in self._obstacles]
            self._near = [o for o in self._near if o[0] < reach]
            self._nearest = min((o[0] for o in self._near), default=math.inf)
        if self._nearest - moved >= self._bound:  # every obstacle is out of reach
            return False
        near = [o for o in self._near if o[0] - moved < self._bound]  # the others are out of reach
        c, s = math.cos(yaw), math.sin(yaw)
        for _, kind, shape, prisms in near:
            for p in prisms:
                centre = (x + c * p.cx - s * p.cy, y + s * p.cx + c * p.cy)
                if kind == "box":
                    box = (*centre, p.hx, p.hy, c, s)
                    if boxes_overlap(box, shape):
                        return True
                else:
                    ox, oy, radius = shape
                    dx, dy = ox - centre[0], oy - centre[1]
                    if box_point_distance(c * dx + s * dy, -s * dx + c * dy, p.hx, p.hy) < radius:
                        return True
        return False

    def _free_share(self, dt: float) -> float:
        """The largest share of ``dt`` that the base can move along its arc unblocked."""
        robot = self.robot
        free, hit = 0.0, 1.0
        v, w = robot.rates
        reach = max(abs(v) + abs(w) * self._bound, 1e-9) * dt
        while (hit - free) * reach > BLOCK_TOLERANCE:
            mid = 0.5 * (free + hit)
            if self._hits_obstacle(robot.base_pose_of(robot.pose_after(mid * dt))):
                hit = mid
            else:
                free = mid
        return free


@functools.lru_cache(maxsize=16)
def _obstacle_table(layout: ArenaLayout, prisms: tuple) -> tuple:
    """Per obstacle of ``layout``: (kind, shape, the robot ``prisms`` to test against it);
    static, so made once per arena and robot."""
    return tuple((*_obstacle_shape(o), _prisms_for_column(prisms, o.height)) for o in layout.obstacles)


def _obstacle_shape(obstacle: Rect | Circle):
    """("box", (cx, cy, hx, hy, cos, sin)) or ("disc", (cx, cy, r))."""
    if isinstance(obstacle, Rect):
        return "box", (obstacle.cx, obstacle.cy, obstacle.hx, obstacle.hy, math.cos(obstacle.yaw),
                       math.sin(obstacle.yaw))
    return "disc", (obstacle.cx, obstacle.cy, obstacle.radius)


def _obstacle_distance(kind: str, shape: tuple, x: float, y: float) -> float:
    """Distance (m) from (x, y) (world) to an obstacle of ``_obstacle_shape``."""
    if kind == "box":
        cx, cy, hx, hy, c, s = shape
        dx, dy = x - cx, y - cy
        return box_point_distance(c * dx + s * dy, -s * dx + c * dy, hx, hy)
    cx, cy, radius = shape
    return max(0.0, math.hypot(x - cx, y - cy) - radius)


def _prisms_for_column(prisms, top: float) -> tuple:
    """The robot prisms to test against a column from the floor to ``top`` (m): those
    that reach it, less any whose footprint lies inside a larger kept one that reaches it
    (that one touches whenever the inner one does)."""
    kept: list = []
    for a in sorted((p for p in prisms if p.z0 < top), key=lambda p: -p.hx * p.hy):
        if not any(abs(a.cx - b.cx) + a.hx <= b.hx and abs(a.cy - b.cy) + a.hy <= b.hy for b in kept):
            kept.append(a)
    return tuple(kept)
