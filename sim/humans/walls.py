"""The arena's static obstacles (walls, pillars, furniture: ArenaLayout.obstacles) as a
reacting person sees them: for each obstacle near her, its surface point nearest to her
centre, the outward unit normal there and her centre's signed distance to it.
"""
from __future__ import annotations

import math

from sim.arenas import Circle, Rect

MARGIN = 0.5
"""She lists the obstacles within reach + MARGIN (m) of where she is, and lists them again
once she has walked as far as the nearest unlisted one is beyond reach (a distance
changes by at most the way walked, so nothing within reach is missed)."""


def obstacle_shapes(obstacles) -> tuple:
    """Per Rect: ("box", cx, cy, hx, hy, cos yaw, sin yaw); per Circle: ("disc", cx, cy, r)
    (m); static, made once per crowd."""
    return tuple(("box", o.cx, o.cy, o.hx, o.hy, math.cos(o.yaw), math.sin(o.yaw)) if isinstance(o, Rect)
                 else ("disc", o.cx, o.cy, o.radius) for o in obstacles if isinstance(o, (Rect, Circle)))


def surface(shape: tuple, x: float, y: float) -> tuple[float, float, float]:
    """(outward unit normal x, y, signed distance (m), negative inside) of ``shape``'s
    surface point nearest to (x, y) (m, world)."""
    if shape[0] == "disc":
        _, cx, cy, r = shape
        dx, dy = x - cx, y - cy
        d = math.hypot(dx, dy)
        return (dx / d, dy / d, d - r) if d > 1e-9 else (1.0, 0.0, -r)
    _, cx, cy, hx, hy, c, s = shape
    dx, dy = x - cx, y - cy
    lx, ly = c * dx + s * dy, -s * dx + c * dy  # in the box frame
    ex, ey = abs(lx) - hx, abs(ly) - hy
    if ex > 0.0 or ey > 0.0:  # outside: toward the nearest point of the box
        qx, qy = math.copysign(max(ex, 0.0), lx), math.copysign(max(ey, 0.0), ly)
        d = math.hypot(qx, qy)
        nx, ny = qx / d, qy / d
    elif ex > ey:  # inside: out through the nearest face
        nx, ny, d = math.copysign(1.0, lx), 0.0, ex
    else:
        nx, ny, d = 0.0, math.copysign(1.0, ly), ey
    return c * nx - s * ny, s * nx + c * ny, d


class NearWalls:
    """The obstacles of ``shapes`` (obstacle_shapes) whose surface is within ``reach`` (m)
    of one walking person's centre."""

    def __init__(self, shapes: tuple, reach: float):
        self.shapes, self.reach = shapes, reach
        self._at, self._slack = (math.inf, math.inf), 0.0  # where she listed them; way she may walk (m)
        self._listed: tuple = ()

    def surfaces(self, x: float, y: float) -> list[tuple[float, float, float]]:
        """[(normal x, normal y, signed distance (m))] (``surface``) of the obstacles
        within ``reach`` of (x, y) (m, world)."""
        if (x - self._at[0]) ** 2 + (y - self._at[1]) ** 2 > self._slack * self._slack:
            distances = [surface(s, x, y)[2] for s in self.shapes]
            self._at = (x, y)
            self._listed = tuple(s for s, d in zip(self.shapes, distances) if d < self.reach + MARGIN)
            self._slack = min((d - self.reach for d in distances if d >= self.reach + MARGIN), default=math.inf)
        near = [surface(s, x, y) for s in self._listed]
        return [n for n in near if n[2] < self.reach]
