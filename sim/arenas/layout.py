"""Top-down 2-D description of an arena: obstacles, walkable regions, queries.

Pure numpy; no MuJoCo objects. World-frame metres, yaw in radians about +z.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from mpf.types import Pose2D

OUTSIDE = "arena/outside"
"""Name reported for points outside every walkable region (behind walls)."""


@dataclass(frozen=True)
class Rect:
    """Oriented rectangle obstacle: centre (m), half sizes (m), yaw (rad), top height (m)."""

    name: str
    cx: float
    cy: float
    hx: float
    hy: float
    yaw: float = 0.0
    height: float = 0.0

    def _local(self, p: np.ndarray) -> np.ndarray:
        """(N, 2) world points -> (N, 2) points in the rectangle frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        d = np.atleast_2d(p) - (self.cx, self.cy)
        return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)

    def distance(self, p: np.ndarray) -> float:
        """Distance (m) from point p (2,) to the rectangle; 0 inside."""
        q = np.abs(self._local(p)[0]) - (self.hx, self.hy)
        return float(np.linalg.norm(np.maximum(q, 0.0)))

    def segment_distance(self, p: np.ndarray, q: np.ndarray) -> float:
        """Distance (m) from segment p-q to the rectangle; 0 if they intersect."""
        a, b = self._local(np.stack([p, q]))
        if _segment_hits_box(a, b, self.hx, self.hy):
            return 0.0
        corners = self.corners_local()
        edges = [(corners[i], corners[(i + 1) % 4]) for i in range(4)]
        return min(_segment_segment_distance(a, b, e0, e1) for e0, e1 in edges)

    def corners_local(self) -> np.ndarray:
        """(4, 2) corners in the rectangle frame, counter-clockwise."""
        return np.array([[-self.hx, -self.hy], [self.hx, -self.hy],
                         [self.hx, self.hy], [-self.hx, self.hy]])

    def polygon(self) -> np.ndarray:
        """(4, 2) world corners, counter-clockwise."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        rot = np.array([[c, -s], [s, c]])
        return self.corners_local() @ rot.T + (self.cx, self.cy)


@dataclass(frozen=True)
class Circle:
    """Circular obstacle (a pillar): centre (m), radius (m), top height (m)."""

    name: str
    cx: float
    cy: float
    radius: float
    height: float = 0.0

    def distance(self, p: np.ndarray) -> float:
        """Distance (m) from point p (2,) to the disc; 0 inside."""
        return max(0.0, float(np.hypot(p[0] - self.cx, p[1] - self.cy)) - self.radius)

    def segment_distance(self, p: np.ndarray, q: np.ndarray) -> float:
        """Distance (m) from segment p-q to the disc; 0 if they intersect."""
        c = np.array([self.cx, self.cy])
        return max(0.0, _point_segment_distance(c, p, q) - self.radius)

    def polygon(self, sides: int = 24) -> np.ndarray:
        """(sides, 2) world vertices of an inscribed regular polygon, counter-clockwise."""
        t = np.linspace(0.0, 2.0 * np.pi, sides, endpoint=False)
        return np.stack([self.cx + self.radius * np.cos(t), self.cy + self.radius * np.sin(t)], axis=1)


@dataclass(frozen=True)
class Region:
    """Axis-aligned walkable rectangle [x0, x1] x [y0, y1] (m)."""

    x0: float
    y0: float
    x1: float
    y1: float

    def contains(self, p: np.ndarray) -> bool:
        return self.x0 <= p[0] <= self.x1 and self.y0 <= p[1] <= self.y1


@dataclass(frozen=True)
class LightInfo:
    """An arena light's as-built diffuse and specular RGB (scaled by set_light_scale)."""

    name: str
    diffuse: tuple[float, float, float]
    specular: tuple[float, float, float]


@dataclass(frozen=True)
class ArenaLayout:
    """Obstacles and walkable floor of a built arena, for waypoint checks and drawing.

    obstacles : rectangles (walls, furniture) and circles (pillars), named "arena/...".
    regions   : walkable floor as a union of axis-aligned rectangles (inner wall faces).
    start     : suggested robot start pose.
    lights    : the arena's lights as built; ambient: as-built ambient RGB.
    """

    arena_type: str
    obstacles: tuple[Rect | Circle, ...]
    regions: tuple[Region, ...]
    start: Pose2D
    lights: tuple[LightInfo, ...]
    ambient: tuple[float, float, float]

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """Walkable bounding box (x_min, y_min, x_max, y_max) in m."""
        return (min(r.x0 for r in self.regions), min(r.y0 for r in self.regions),
                max(r.x1 for r in self.regions), max(r.y1 for r in self.regions))

    def contains_obstacle(self, point, margin: float = 0.0) -> str | None:
        """Name of the obstacle within `margin` (m) of `point` (2,), OUTSIDE if the point is
        not on the walkable floor, else None."""
        p = np.asarray(point, dtype=float)[:2]
        for ob in self.obstacles:
            if ob.distance(p) <= margin:
                return ob.name
        if not any(r.contains(p) for r in self.regions):
            return OUTSIDE
        return None

    def near(self, point, reach: float) -> "ArenaLayout":
        """This layout with only the obstacles within ``reach`` (m) of ``point`` (2,): the same
        answers for any point or segment lying within ``reach - margin`` of ``point``."""
        p = np.asarray(point, dtype=float)[:2]
        return dataclasses.replace(self, obstacles=tuple(ob for ob in self.obstacles if ob.distance(p) <= reach))

    def segment_blocked(self, p, q, margin: float = 0.0) -> str | None:
        """Name of the first obstacle (in `obstacles` order) within `margin` (m) of the segment
        p-q (2,) each, OUTSIDE if an end point is off the walkable floor, else None."""
        a = np.asarray(p, dtype=float)[:2]
        b = np.asarray(q, dtype=float)[:2]
        for ob in self.obstacles:
            if ob.segment_distance(a, b) <= margin:
                return ob.name
        if not all(any(r.contains(x) for r in self.regions) for x in (a, b)):
            return OUTSIDE
        return None

    def polygons(self) -> list[np.ndarray]:
        """Obstacle outlines as (K, 2) world-point arrays, in `obstacles` order."""
        return [ob.polygon() for ob in self.obstacles]

    def suggested_start(self) -> Pose2D:
        """Robot start pose (m, rad): the origin facing +x, clear of obstacles."""
        return self.start


def _point_segment_distance(c: np.ndarray, p: np.ndarray, q: np.ndarray) -> float:
    d = q - p
    denom = float(d @ d)
    t = 0.0 if denom == 0.0 else float(np.clip((c - p) @ d / denom, 0.0, 1.0))
    return float(np.linalg.norm(p + t * d - c))


def _segment_segment_distance(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> float:
    """Distance between segments a-b and c-d that do not intersect."""
    return min(_point_segment_distance(a, c, d), _point_segment_distance(b, c, d),
               _point_segment_distance(c, a, b), _point_segment_distance(d, a, b))


def _segment_hits_box(a: np.ndarray, b: np.ndarray, hx: float, hy: float) -> bool:
    """Whether segment a-b (box frame) meets the box |x| <= hx, |y| <= hy (slab clipping)."""
    t0, t1 = 0.0, 1.0
    d = b - a
    for axis, h in ((0, hx), (1, hy)):
        if abs(d[axis]) < 1e-12:
            if abs(a[axis]) > h:
                return False
            continue
        ta, tb = sorted(((-h - a[axis]) / d[axis], (h - a[axis]) / d[axis]))
        t0, t1 = max(t0, ta), min(t1, tb)
        if t0 > t1:
            return False
    return True
