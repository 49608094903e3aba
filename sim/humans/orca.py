"""Optimal reciprocal collision avoidance (van den Berg, Guy, Lin & Manocha, "Reciprocal
n-body collision avoidance", ISRR 2009), written out from the paper.

For each other body B, the velocity obstacle VO_{A|B}^tau (the relative velocities that
collide within TIME_HORIZON) gives u, the smallest change of the relative velocity that
leaves it, and n, the outward normal at its boundary; A's permitted velocities are the
half-plane ORCA_{A|B} = {v : (v - (v_A + share u)) . n >= 0}, share = 1/2 for another
person who reacts (she takes the other half) and 1 for the robot or a scripted person
(they do not). A's new velocity is the one closest to her preferred velocity in the
intersection of the half-planes and the disc |v| <= max speed (an incremental 2-D linear
program, section 5.2); when that is empty, the velocity that least violates the
half-planes, by the same program over the penetration depth (section 5.3).
Walls, pillars and furniture (a simpler rule than the paper's polygon obstacles): each
obstacle within RANGE is seen at its surface point nearest to her (sim/humans/walls.py),
normal n, her centre d from it; her velocity toward it may close the gap to her disc
within TIME_HORIZON at most, v . n >= -(d - radius) / TIME_HORIZON (or, already
overlapping, must open it within one step); she takes all of it, and the least-violating
program never relaxes these lines (RVO2's obstacle lines), so she slides along a wall.
Scalar floats only, like the rest of the people's motion.
"""
from __future__ import annotations

import math

TIME_HORIZON = 2.0
"""How far ahead (s) collisions are avoided."""
RANGE = 4.0
"""Bodies farther than this (m, centre to centre) are ignored."""
EPS = 1e-9


def _det(ax: float, ay: float, bx: float, by: float) -> float:
    return ax * by - ay * bx


def half_plane(px: float, py: float, vx: float, vy: float, ax: float, ay: float, radii: float, share: float,
               dt: float) -> tuple[float, float, float, float]:
    """ORCA_{A|B} as its boundary line (point x, point y, unit direction x, y), the
    permitted side on the left: ``p`` = B's position - A's (m), ``v`` = A's velocity - B's
    (m/s), ``a`` = A's velocity (m/s), ``radii`` = the sum of the radii (m), ``share`` of
    u that A takes, ``dt`` (s) the step (used when the two already overlap)."""
    dist2 = px * px + py * py
    r2 = radii * radii
    if dist2 > r2:
        wx, wy = vx - px / TIME_HORIZON, vy - py / TIME_HORIZON  # from the cut-off circle's centre
        w2 = wx * wx + wy * wy
        dot = wx * px + wy * py
        if dot < 0.0 and dot * dot > r2 * w2:  # nearest boundary point on the cut-off circle
            w = math.sqrt(w2)
            nx, ny = wx / w, wy / w
            dirx, diry = ny, -nx
            ux, uy = (radii / TIME_HORIZON - w) * nx, (radii / TIME_HORIZON - w) * ny
        else:  # on a leg of the cone
            leg = math.sqrt(dist2 - r2)
            if _det(px, py, wx, wy) > 0.0:  # left leg
                dirx, diry = (px * leg - py * radii) / dist2, (px * radii + py * leg) / dist2
            else:  # right leg, direction reversed so that the permitted side stays on the left
                dirx, diry = -(px * leg + py * radii) / dist2, -(-px * radii + py * leg) / dist2
            along = vx * dirx + vy * diry
            ux, uy = along * dirx - vx, along * diry - vy
    else:  # overlapping: separate within one step
        wx, wy = vx - px / dt, vy - py / dt
        w = math.hypot(wx, wy)
        nx, ny = (wx / w, wy / w) if w > EPS else (-px, -py) if dist2 > EPS else (1.0, 0.0)
        dirx, diry = ny, -nx
        ux, uy = (radii / dt - w) * nx, (radii / dt - w) * ny
    return ax + share * ux, ay + share * uy, dirx, diry


def _on_line(lines, i: int, radius: float, opt: tuple[float, float], direction: bool, result):
    """Section 5.2's 1-D program on line i subject to lines[:i] and |v| <= radius:
    the point closest to ``opt`` (or farthest along the unit vector ``opt`` when
    ``direction``); None when infeasible."""
    px, py, dx, dy = lines[i]
    dot = px * dx + py * dy
    disc = dot * dot + radius * radius - (px * px + py * py)
    if disc < 0.0:
        return None
    root = math.sqrt(disc)
    left, right = -dot - root, -dot + root
    for jx, jy, jdx, jdy in lines[:i]:
        denominator = _det(dx, dy, jdx, jdy)
        numerator = _det(jdx, jdy, px - jx, py - jy)
        if abs(denominator) <= EPS:  # parallel lines
            if numerator < 0.0:
                return None
            continue
        t = numerator / denominator
        if denominator >= 0.0:
            right = min(right, t)
        else:
            left = max(left, t)
        if left > right:
            return None
    if direction:
        t = right if opt[0] * dx + opt[1] * dy > 0.0 else left
    else:
        t = min(max(dx * (opt[0] - px) + dy * (opt[1] - py), left), right)
    return px + t * dx, py + t * dy


def _solve(lines, radius: float, opt: tuple[float, float], direction: bool = False):
    """Section 5.2's incremental 2-D program: (velocity, index of the first line that made
    it infeasible, or len(lines))."""
    ox, oy = opt
    if direction:
        result = ox * radius, oy * radius
    elif ox * ox + oy * oy > radius * radius:
        n = math.hypot(ox, oy)
        result = ox / n * radius, oy / n * radius
    else:
        result = opt
    for i, (px, py, dx, dy) in enumerate(lines):
        if _det(dx, dy, px - result[0], py - result[1]) > 0.0:  # result violates line i
            moved = _on_line(lines, i, radius, opt, direction, result)
            if moved is None:
                return result, i
            result = moved
    return result, len(lines)


def wall_line(nx: float, ny: float, distance: float, radius: float, dt: float) -> tuple[float, float, float, float]:
    """The half-plane v . n >= -(distance - radius) / TIME_HORIZON (overlapping:
    >= (radius - distance) / dt) as a line (point x, y, unit direction x, y), the
    permitted side on the left: ``n`` the obstacle's outward unit normal, ``distance``
    (m) her centre's from its surface, ``radius`` (m) hers, ``dt`` (s) the step."""
    gap = distance - radius
    speed = -gap / TIME_HORIZON if gap > 0.0 else -gap / dt
    return speed * nx, speed * ny, ny, -nx


def _least_violating(lines, fixed: int, begin: int, radius: float, result):
    """Section 5.3: the velocity minimising the largest penetration into lines[begin:],
    keeping lines[:fixed] (the obstacles') satisfied as they are."""
    distance = 0.0
    for i in range(begin, len(lines)):
        px, py, dx, dy = lines[i]
        if _det(dx, dy, px - result[0], py - result[1]) <= distance:
            continue
        projected = list(lines[:fixed])
        for jx, jy, jdx, jdy in lines[fixed:i]:
            determinant = _det(dx, dy, jdx, jdy)
            if abs(determinant) <= EPS:
                if dx * jdx + dy * jdy > 0.0:  # same direction: no constraint
                    continue
                qx, qy = 0.5 * (px + jx), 0.5 * (py + jy)
            else:
                t = _det(jdx, jdy, px - jx, py - jy) / determinant
                qx, qy = px + t * dx, py + t * dy
            ex, ey = jdx - dx, jdy - dy
            norm = math.hypot(ex, ey)
            projected.append((qx, qy, ex / norm, ey / norm))
        candidate, failed = _solve(projected, radius, (-dy, dx), direction=True)
        if failed == len(projected):
            result = candidate
        distance = _det(dx, dy, px - result[0], py - result[1])
    return result


def new_velocity(x: float, y: float, vx: float, vy: float, radius: float, preferred: tuple[float, float],
                 max_speed: float, others, walls, dt: float) -> tuple[float, float]:
    """Her ORCA velocity (m/s) at (x, y) (m) with velocity (vx, vy) (m/s) and ``radius``
    (m): closest to ``preferred`` (m/s) within ``max_speed`` (m/s), avoiding ``others`` =
    [(x, y, vx, vy, radius, share)] (m, m/s, m, her share of the avoidance) and ``walls``
    = [(outward normal x, y, signed distance of her centre (m))] over TIME_HORIZON;
    ``dt`` (s) the step."""
    lines = [wall_line(nx, ny, distance, radius, dt) for nx, ny, distance in walls]
    fixed = len(lines)
    lines += [half_plane(ox - x, oy - y, vx - ovx, vy - ovy, vx, vy, radius + oradius, share, dt)
              for ox, oy, ovx, ovy, oradius, share in others
              if (ox - x) ** 2 + (oy - y) ** 2 <= RANGE * RANGE]
    result, failed = _solve(lines, max_speed, preferred)
    if failed < len(lines):
        result = _least_violating(lines, fixed, failed, max_speed, result)
    return result
