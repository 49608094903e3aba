"""Every person's planar motion in a scene: scripted, or steered around the robot and the
others (``react``).

A person with ``react: none`` is her script (``MotionModel``), exactly as before. A person
with ``react: social_force`` or ``orca`` walks after her script: the script still runs
(its waypoints, waits, speeds and timing unchanged) and gives where she should be; her
preferred velocity is the script's velocity plus the gap to that point over CATCH_UP,
at most CATCH_UP_SPEED faster than the script (or than WALKING while the script
stands), and the model (sim/humans/social_force.py
or sim/humans/orca.py) bends it around the robot (a disc of ``robot_radius`` moving at
its velocity) and the other people (discs of their collision radius). So she keeps to
her script where she can, and catches up after stepping aside. Everything is
deterministic floats; nothing is drawn at random.
"""
from __future__ import annotations

import math

from sim.humans.build import collision_radius
from sim.humans.config import PersonConfig
from sim.humans.motion import MAX_DT, YAW_RATE, MotionModel, MotionState
from sim.humans import orca, social_force

CATCH_UP = 0.5
"""Time (s) in which she means to close the gap to her scripted position."""
WALKING = 1.0
"""Speed (m/s) she may walk at to catch up or step aside even while her script stands."""
CATCH_UP_SPEED = 0.4
"""How much faster (m/s) than her script (or WALKING) she walks at most."""
MOVING = 0.05
"""Speed (m/s) above which she faces her direction of travel (else her script's heading)."""


class SteeredMotion:
    """A reacting person: her ``script`` and her steered planar state (same accessors as
    MotionModel: ``position``, ``velocity``, ``state``)."""

    def __init__(self, script: MotionModel, react: str, radius: float):
        self.script, self.react, self.radius = script, react, radius
        s = script.state
        self._x, self._y, self._yaw = s.x, s.y, s.yaw
        self._vx = self._vy = 0.0
        self._state: MotionState | None = None

    @property
    def position(self) -> tuple[float, float]:
        return self._x, self._y

    @property
    def velocity(self) -> tuple[float, float]:
        return self._vx, self._vy

    @property
    def state(self) -> MotionState:
        if self._state is None:
            self._state = MotionState(self._x, self._y, self._yaw, math.hypot(self._vx, self._vy),
                                      self._vx, self._vy)
        return self._state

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

    def step(self, h: float, others) -> None:
        """Move over ``h`` s among ``others`` = [(x, y, vx, vy, radius, share)] (m, m/s, m;
        share of the avoidance she takes, for ORCA), seen at the start of the step."""
        preferred, limit = self.preferred()
        if self.react == "orca":
            vx, vy = orca.new_velocity(self._x, self._y, self._vx, self._vy, self.radius, preferred, limit,
                                       others, h)
        else:
            ax, ay = social_force.acceleration(self._x, self._y, self._vx, self._vy, self.radius, preferred,
                                               others)
            vx, vy = self._vx + ax * h, self._vy + ay * h
            speed = math.hypot(vx, vy)
            if speed > limit:
                vx, vy = vx * limit / speed, vy * limit / speed
        self._vx, self._vy = vx, vy
        self._x += vx * h
        self._y += vy * h
        moving = math.hypot(vx, vy) > MOVING
        heading = math.atan2(vy, vx) if moving else self.script.state.yaw
        turn = (heading - self._yaw + math.pi) % (2 * math.pi) - math.pi
        turn = min(max(turn, -YAW_RATE * h), YAW_RATE * h)
        self._yaw = (self._yaw + turn + math.pi) % (2 * math.pi) - math.pi
        self._state = None


class Crowd:
    """The motions of ``people`` (resolved PersonConfigs), in their order, around a robot
    seen as a disc of ``robot_radius`` (m)."""

    def __init__(self, people: tuple[PersonConfig, ...], robot_radius: float):
        self.robot_radius = float(robot_radius)
        self.scripts = [MotionModel(p) for p in people]
        self.radii = [collision_radius(p.body, float(p.shoulder_width)) for p in people]
        self.motions = [script if p.react == "none" else SteeredMotion(script, p.react, r)
                        for p, script, r in zip(people, self.scripts, self.radii)]
        self._steered = [m for m in self.motions if isinstance(m, SteeredMotion)]
        self._t = 0.0

    def advance(self, t: float, rx: float, ry: float, rvx: float, rvy: float) -> None:
        """Move everyone to time ``t`` (s, non-decreasing) with the robot at (rx, ry) (m,
        world) moving at (rvx, rvy) (m/s)."""
        if not self._steered:
            for script in self.scripts:
                script.integrate(t, rx, ry)
            return
        now = self._t
        n = math.ceil((t - now) / MAX_DT - 1e-9)
        for k in range(n):
            h = min(MAX_DT, t - now)
            seen = [(*m.position, *m.velocity, r, 0.5 if isinstance(m, SteeredMotion) else 1.0)
                    for m, r in zip(self.motions, self.radii)]
            robot = (rx, ry, rvx, rvy, self.robot_radius, 1.0)
            now = t if k == n - 1 else now + h
            for script in self.scripts:
                script.integrate(now, rx, ry)
            for i, motion in enumerate(self.motions):
                if isinstance(motion, SteeredMotion):
                    motion.step(h, [robot] + seen[:i] + seen[i + 1:])
        self._t = max(self._t, t)
