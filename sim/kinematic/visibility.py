"""Whether the camera sees the target, from 2-D geometry (the env's ``state`` mode).

The target counts as in view when all three hold:

1. field of view: its axis, at the lens height, projects inside the image width
   (as CameraModel.project does, pitch included);
2. range: it is no further than where its full height would shrink to the oracle
   detector's ``min_height_px`` (DetectorNoise, scaled to the image height);
3. occlusion: of RAYS lines of sight from the lens to points spread across its width
   (a disc of half the shoulder width, seen side-on) that lie inside the field of view,
   a share of at least the detector's ``min_visible_fraction`` is clear. A line is
   blocked by another person's disc (half their shoulder width) whose centre is nearer
   than the target's, or by an arena obstacle taller than the lens (walls, pillars,
   shelves; lower furniture hides only legs and is ignored).

Approximations: one horizontal plane at the lens height (no partial vertical
occlusion), bodies as discs, no image-border clipping of the width, no lighting.
Pure Python floats: it runs every step, and the candidate walls near a line of sight
are cached per (lens cell, target cell) of a CELL grid.
"""
from __future__ import annotations

import functools
import math

from mpf.camera import CameraModel
from mpf.types import Pose2D
from sim.arenas import ArenaLayout, Circle, Rect
from sim.detector.config import px_scale
from sim.scenario import Scenario

RAYS = 8
"""Lines of sight spread across the target's width."""
CELL = 0.5
"""Grid cell (m) of the wall-candidate cache."""


class TargetVisibility:
    """The in-view test of ``scenario``'s person ``target`` in ``layout`` for ``camera``."""

    def __init__(self, scenario: Scenario, layout: ArenaLayout, camera: CameraModel, target: int):
        k, mount = camera.intrinsics, camera.mount
        if mount.roll or mount.yaw or mount.y:
            raise ValueError("TargetVisibility needs a camera on base_link's x axis, facing forward")
        cos_pitch = math.cos(mount.pitch)
        self._left = k.cx * cos_pitch / k.fx               # largest y / x still inside (u >= 0)
        self._right = (k.width - k.cx) * cos_pitch / k.fx  # largest -y / x (u <= width)
        self._mount_x = mount.x
        detector = scenario.detector
        self.range = k.fy * float(scenario.people[target].height) / (detector.min_height_px * px_scale(k.height))
        """Furthest distance (m) at which the target counts as in view."""
        self._min_share = detector.min_visible_fraction
        self._target = target
        radii = [0.5 * float(p.shoulder_width) for p in scenario.people]
        self._radius = radii[target]
        self._offsets = [self._radius * (2 * i / (RAYS - 1) - 1) for i in range(RAYS)]
        self._others = [(i, radii[i]) for i in range(len(radii)) if i != target]
        self._edges, self._pillars = _tall_obstacles(layout, mount.z)
        self._cache: dict[tuple[int, int, int, int], tuple] = {}

    def in_view(self, robot: Pose2D, people_xy) -> bool:
        """Whether the target is in view with base_link at ``robot`` (world) and the
        people at ``people_xy`` (P sequences (x, y), world, m)."""
        c, s = math.cos(robot.yaw), math.sin(robot.yaw)
        lx, ly = robot.x + self._mount_x * c, robot.y + self._mount_x * s
        tx, ty = people_xy[self._target]
        dx, dy = tx - lx, ty - ly
        ahead, side = c * dx + s * dy, -s * dx + c * dy
        if ahead <= 0.0 or not -self._right * ahead <= side <= self._left * ahead:
            return False
        distance = math.hypot(dx, dy)
        if distance > self.range:
            return False
        blockers = self._occluders(lx, ly, dx, dy, distance, people_xy)
        if not blockers:
            return True
        nx, ny = -dy / distance, dx / distance
        rays = []
        for o in self._offsets:
            rx, ry = dx + o * nx, dy + o * ny  # lens -> a point across the target's width
            ra, rs = c * rx + s * ry, -s * rx + c * ry
            if ra > 0.0 and -self._right * ra <= rs <= self._left * ra:
                rays.append((rx, ry))
        needed = math.ceil(self._min_share * len(rays) - 1e-9)
        clear = 0
        for rx, ry in rays:
            if clear >= needed:
                break
            clear += not any(hit(rx, ry) for hit in blockers)
        return clear >= needed

    def _occluders(self, lx, ly, dx, dy, distance, people_xy) -> list:
        """Tests ray -> blocked (ray: lens-relative end point) of the occluders that can
        reach the lines of sight."""
        blockers = []
        reach = self._radius
        for i, r in self._others:
            px, py = people_xy[i]
            px, py = px - lx, py - ly
            along = (px * dx + py * dy) / distance
            if along < distance and abs(px * dy - py * dx) / distance < reach + r:
                blockers.append(_disc_test(px, py, r))
        for cx, cy, r in self._pillars:
            px, py = cx - lx, cy - ly
            along = (px * dx + py * dy) / distance
            if -r < along < distance + r and abs(px * dy - py * dx) / distance < reach + r:
                blockers.append(_disc_test(px, py, r))
        for ax, ay, fx, fy in self._walls_near(lx, ly, lx + dx, ly + dy):
            blockers.append(_edge_test(ax - lx, ay - ly, fx, fy))
        return blockers

    def _walls_near(self, lx, ly, tx, ty) -> tuple:
        """Edges whose bounding box meets the (cached, cell-rounded) box of the sight lines."""
        key = (math.floor(lx / CELL), math.floor(ly / CELL), math.floor(tx / CELL), math.floor(ty / CELL))
        found = self._cache.get(key)
        if found is None:
            pad = self._radius  # the lines of sight end within it of the target's axis
            x0, x1 = min(key[0], key[2]) * CELL - pad, (max(key[0], key[2]) + 1) * CELL + pad
            y0, y1 = min(key[1], key[3]) * CELL - pad, (max(key[1], key[3]) + 1) * CELL + pad
            found = tuple(e[:4] for e in self._edges if e[4] <= x1 and e[6] >= x0 and e[5] <= y1 and e[7] >= y0)
            self._cache[key] = found
        return found


@functools.lru_cache(maxsize=16)
def _tall_obstacles(layout: ArenaLayout, lens_z: float) -> tuple[tuple, tuple]:
    """The obstacles of ``layout`` taller than ``lens_z`` (m): the rectangles' edges
    (ax, ay, fx, fy, x_lo, y_lo, x_hi, y_hi) (from a, along f, with their bounding box)
    and the pillars (cx, cy, r); static, so made once per arena and camera height."""
    tall = [o for o in layout.obstacles if o.height > lens_z]
    edges = []
    for o in tall:
        if isinstance(o, Rect):
            q = o.polygon()
            for i in range(4):
                (ax, ay), (bx, by) = q[i], q[(i + 1) % 4]
                edges.append((float(ax), float(ay), float(bx - ax), float(by - ay),
                              min(ax, bx), min(ay, by), max(ax, bx), max(ay, by)))
    return tuple(edges), tuple((o.cx, o.cy, o.radius) for o in tall if isinstance(o, Circle))


def _disc_test(px: float, py: float, r: float):
    """ray -> whether the segment from the origin to ray passes within r of (px, py)."""
    r2 = r * r

    def hit(rx: float, ry: float) -> bool:
        t = min(max((px * rx + py * ry) / (rx * rx + ry * ry), 0.0), 1.0)
        gx, gy = t * rx - px, t * ry - py
        return gx * gx + gy * gy < r2
    return hit


def _edge_test(ax: float, ay: float, fx: float, fy: float):
    """ray -> whether the segment from the origin to ray crosses the edge a + u f."""
    cross_af = ax * fy - ay * fx

    def hit(rx: float, ry: float) -> bool:
        den = rx * fy - ry * fx
        if den == 0.0:
            return False
        t = cross_af / den
        u = (ax * ry - ay * rx) / den
        return 0.0 <= t <= 1.0 and 0.0 <= u <= 1.0
    return hit
