"""Every person's planar motion in a scene: scripted, or steered around the robot, the
others and the arena's obstacles (``react``).

A person with ``react: none`` is her script (``MotionModel``), exactly as before. A person
with ``react: social_force`` or ``orca`` walks after her script: the script still runs
(its waypoints, waits, speeds and timing unchanged) and gives where she should be; her
preferred velocity is the script's velocity plus the gap to that point over CATCH_UP,
at most CATCH_UP_SPEED faster than the script (or than WALKING while the script
stands), and the model (sim/humans/social_force.py or sim/humans/orca.py) bends it
around the robot (a disc of ``robot_radius`` moving at its velocity), the other people
(discs of their collision radius) and the walls, pillars and furniture
(sim/humans/walls.py). So she keeps to her script where she can, and catches up after
stepping aside. She chooses her velocity every STEP seconds from where everyone is then
and walks it in a straight line until the next choice, turning toward it at YAW_RATE.
Everything is deterministic floats; nothing is drawn at random.
"""
from __future__ import annotations

import math

from sim.humans import orca, social_force
from sim.humans.build import collision_radius
from sim.humans.config import PersonConfig
from sim.humans.motion import YAW_RATE, MotionModel, MotionState, PlanarMotion
from sim.humans.walls import NearWalls, obstacle_shapes

CATCH_UP = 0.5
"""Time (s) in which she means to close the gap to her scripted position."""
WALKING = 1.0
"""Speed (m/s) she may walk at to catch up or step aside even while her script stands."""
CATCH_UP_SPEED = 0.4
"""How much faster (m/s) than her script (or WALKING) she walks at most."""
MOVING = 0.05
"""Speed (m/s) above which she faces her direction of travel (else her script's heading)."""
STEP = 0.25
"""Interval (s) between her choices of velocity (RVO2's examples and CrowdNav's simulated
crowds step at 0.25 s too); her script still runs in sub-steps of MAX_DT. Choosing at
every 50 Hz tick made the kinematic state mode 4x slower on crowd_react; at 0.1 s it
ran at 0.6x the speed of the same scene without react, at 0.25 s at 0.8x."""
WALL_SUBSTEPS = 5
"""Sub-steps (of STEP / 5 = 0.05 s) her relaxation and the walls' push are integrated in
per choice (h^2 U0 / R_WALL^2 = 0.6: stable)."""


class SteeredMotion(PlanarMotion):
    """A reacting person: her ``script`` and her steered planar state (same accessors as
    MotionModel: ``position``, ``velocity``, ``state``); ``walls`` the obstacles she sees."""

    def __init__(self, script: MotionModel, react: str, radius: float, walls: NearWalls):
        self.script, self.react, self.radius, self.walls = script, react, radius, walls
        s = script.state
        self._x, self._y, self._yaw = s.x, s.y, s.yaw
        self._vx = self._vy = 0.0
        self._force_v = (0.0, 0.0)  # social force: her velocity where the last sub-steps ended (m/s)
        self._heading, self._turning = self._yaw, 0.0  # she turns toward heading (rad) for turning (s)
        self._state: MotionState | None = None

    def _heading_now(self) -> float:
        return self._turned()

    def _turned(self) -> float:
        """Her yaw (rad): turned toward the heading at YAW_RATE since her last choice."""
        turn = (self._heading - self._yaw + math.pi) % (2 * math.pi) - math.pi
        most = YAW_RATE * self._turning
        turn = min(max(turn, -most), most)
        return (self._yaw + turn + math.pi) % (2 * math.pi) - math.pi

    def drift(self, h: float) -> None:
        """Walk her chosen velocity for ``h`` s."""
        self._x += self._vx * h
        self._y += self._vy * h
        self._turning += h
        self._state = None

    def preferred(self) -> tuple[tuple[float, float], float]:
        """(preferred velocity (m/s), largest speed (m/s)) toward the script's state now."""
        gx, gy = self.script.position
        svx, svy = self.script.velocity
        limit = max(math.hypot(svx, svy), WALKING) + CATCH_UP_SPEED
        px, py = svx + (gx - self._x) / CATCH_UP, svy + (gy - self._y) / CATCH_UP
        speed = math.hypot(px, py)
        if speed > limit:
            px, py = px * limit / speed, py * limit / speed
        return (px, py), limit

    def choose(self, others) -> None:
        """Choose her velocity for the next STEP among ``others`` = [(x, y, vx, vy, radius,
        share)] (m, m/s, m; share of the avoidance she takes, for ORCA) and her walls."""
        self._yaw, self._turning = self._turned(), 0.0
        preferred, limit = self.preferred()
        if self.react == "orca":
            vx, vy = orca.new_velocity(self._x, self._y, self._vx, self._vy, self.radius, preferred, limit,
                                       others, self.walls.surfaces(self._x, self._y), STEP)
        else:
            vx, vy = self._social_force_walk(preferred, limit, others)
        self._vx, self._vy = vx, vy
        self._heading = math.atan2(vy, vx) if math.hypot(vx, vy) > MOVING else self.script.state.yaw
        self._state = None

    def _social_force_walk(self, preferred: tuple[float, float], limit: float, others) -> tuple[float, float]:
        """The velocity (m/s) she walks for the next STEP: the social force integrated over it
        (semi-implicit Euler from the velocity the last integration ended at), as the
        straight line from her position to where it ends. The other bodies' push is taken
        once, where everyone is now; her relaxation and the walls' push, whose field is the
        steepest (U0 / R_WALL^2 = 250 s^-2), in WALL_SUBSTEPS: one Euler step of STEP
        overshoots it, and squeezed between a wall and the robot she swung from side to side
        at up to 10 m/s^2."""
        h = STEP / WALL_SUBSTEPS
        x, y, (vx, vy) = self._x, self._y, self._force_v
        bx, by = social_force.body_push(x, y, vx, vy, self.radius, others)
        for _ in range(WALL_SUBSTEPS):
            rx, ry = social_force.relaxation(vx, vy, preferred)
            wx, wy = social_force.wall_push(self.radius, self.walls.surfaces(x, y))
            vx, vy = vx + (rx + wx + bx) * h, vy + (ry + wy + by) * h
            speed = math.hypot(vx, vy)
            if speed > limit:
                vx, vy = vx * limit / speed, vy * limit / speed
            x, y = x + vx * h, y + vy * h
        self._force_v = (vx, vy)
        return (x - self._x) / STEP, (y - self._y) / STEP


class Crowd:
    """The motions of ``people`` (resolved PersonConfigs), in their order, around a robot
    seen as a disc of ``robot_radius`` (m), in an arena of ``obstacles``
    (ArenaLayout.obstacles); ``corner_cuts`` (sim.scenario.corner_cuts), per person, how
    far her path may cut each corner (None: MotionModel's default)."""

    def __init__(self, people: tuple[PersonConfig, ...], robot_radius: float, obstacles=(),
                 corner_cuts: tuple[tuple[float, ...], ...] | None = None):
        self.robot_radius = float(robot_radius)
        cuts = corner_cuts if corner_cuts is not None else (None,) * len(people)
        self.scripts = [MotionModel(p, c) for p, c in zip(people, cuts)]
        self.radii = [collision_radius(p.body, float(p.shoulder_width)) for p in people]
        shapes = obstacle_shapes(obstacles)
        reach = {"social_force": social_force.WALL_RANGE, "orca": orca.RANGE}
        self.motions = [script if p.react == "none"
                        else SteeredMotion(script, p.react, r, NearWalls(shapes, reach[p.react]))
                        for p, script, r in zip(people, self.scripts, self.radii)]
        self._steered = [m for m in self.motions if isinstance(m, SteeredMotion)]
        self._scripted = [m for m in self.motions if not isinstance(m, SteeredMotion)]
        self._shares = [0.5 if isinstance(m, SteeredMotion) else 1.0 for m in self.motions]
        self._t, self._choices = 0.0, 0  # time (s) of everyone's state; choices made

    def advance(self, t: float, rx: float, ry: float, rvx: float, rvy: float) -> None:
        """Move everyone to time ``t`` (s, non-decreasing) with the robot at (rx, ry) (m,
        world) moving at (rvx, rvy) (m/s); reacting people choose their velocities at each
        multiple of STEP passed."""
        while self._steered and self._choices * STEP <= t + 1e-9:
            when = min(self._choices * STEP, t)
            self._move(when, rx, ry)
            for motion in self._steered:
                motion.script.integrate(when, rx, ry)
            self._choose(rx, ry, rvx, rvy)
            self._choices += 1
        self._move(t, rx, ry)

    def _move(self, t: float, rx: float, ry: float) -> None:
        """Scripted people to ``t`` (s), reacting people along their chosen velocities."""
        for script in self._scripted:
            script.integrate(t, rx, ry)
        h = t - self._t
        if h > 0.0:
            for motion in self._steered:
                motion.drift(h)
            self._t = t

    def _choose(self, rx: float, ry: float, rvx: float, rvy: float) -> None:
        """Every reacting person chooses, seeing the robot and the other people."""
        seen = [(*m.position, *m.velocity, r, share) for m, r, share in zip(self.motions, self.radii, self._shares)]
        robot = (rx, ry, rvx, rvy, self.robot_radius, 1.0)
        for i, motion in enumerate(self.motions):
            if motion.__class__ is SteeredMotion:
                motion.choose([robot] + seen[:i] + seen[i + 1:])
