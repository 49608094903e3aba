"""Vectorised free-floor queries over an arena layout (many points at once).

``ArenaLayout.contains_obstacle`` answers one point per call in Python; placing
people for thousands of frames asks for millions, so this keeps the obstacles as
arrays. Distances are in metres, points (N, 2) world x, y.
"""
from __future__ import annotations

import numpy as np

from sim.arenas import ArenaLayout, Circle, Rect

SIGHT_HEIGHT = 1.0
"""Obstacles at least this tall (m) block the line of sight; lower ones (tables, a
sofa) are left to occlude legs."""
SIGHT_STEP = 0.25
"""Spacing (m) of the points checked along a line of sight."""


class FreeFloor:
    """Clearance of world points from the obstacles of ``layout``."""

    def __init__(self, layout: ArenaLayout):
        rects = [o for o in layout.obstacles if isinstance(o, Rect)]
        circles = [o for o in layout.obstacles if isinstance(o, Circle)]
        self._rects = np.array([[r.cx, r.cy, r.hx, r.hy, np.cos(r.yaw), np.sin(r.yaw), r.height]
                                for r in rects]).reshape(-1, 7)
        self._circles = np.array([[c.cx, c.cy, c.radius, c.height] for c in circles]).reshape(-1, 4)
        self._regions = np.array([[r.x0, r.y0, r.x1, r.y1] for r in layout.regions]).reshape(-1, 4)
        self.bounds = layout.bounds

    def clearance(self, points: np.ndarray, min_height: float = 0.0) -> np.ndarray:
        """(N,) distance (m) of each point to the nearest obstacle at least ``min_height``
        tall (0 inside one; inf without obstacles); -1 off the walkable floor."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        best = np.full(len(p), np.inf)
        r = self._rects[self._rects[:, 6] >= min_height]
        if len(r):
            d = p[:, None, :] - r[None, :, :2]
            lx = np.abs(r[:, 4] * d[..., 0] + r[:, 5] * d[..., 1]) - r[:, 2]
            ly = np.abs(-r[:, 5] * d[..., 0] + r[:, 4] * d[..., 1]) - r[:, 3]
            best = np.minimum(best, np.hypot(np.maximum(lx, 0), np.maximum(ly, 0)).min(1))
        c = self._circles[self._circles[:, 3] >= min_height]
        if len(c):
            dist = np.hypot(p[:, None, 0] - c[:, 0], p[:, None, 1] - c[:, 1]) - c[:, 2]
            best = np.minimum(best, np.maximum(dist, 0).min(1))
        g = self._regions
        inside = ((p[:, None, 0] >= g[:, 0]) & (p[:, None, 0] <= g[:, 2])
                  & (p[:, None, 1] >= g[:, 1]) & (p[:, None, 1] <= g[:, 3])).any(1)
        return np.where(inside, best, -1.0)

    def free(self, points: np.ndarray, margin: float) -> np.ndarray:
        """(N,) bool: on the walkable floor and more than ``margin`` m from any obstacle."""
        return self.clearance(points) > margin

    def in_sight(self, origin: np.ndarray, points: np.ndarray) -> np.ndarray:
        """(N,) bool: no tall obstacle (>= SIGHT_HEIGHT) on the segment origin -> point,
        checked every SIGHT_STEP m."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        length = np.linalg.norm(p - origin, axis=1).max(initial=0.0)
        steps = np.linspace(0.0, 1.0, max(2, int(np.ceil(length / SIGHT_STEP)) + 1))
        probes = origin + steps[None, :, None] * (p - origin)[:, None, :]
        clear = self.clearance(probes.reshape(-1, 2), SIGHT_HEIGHT) > 0
        return clear.reshape(len(p), len(steps)).all(1)
