"""The social force model of pedestrian motion (Helbing & Molnar, "Social force model
for pedestrian dynamics", Phys. Rev. E 51, 1995), written out from the paper.

A pedestrian relaxes toward her preferred velocity with time constant TAU and is pushed
away from every other body (person or robot) by the gradient of a repulsive potential
V(b) = V0 exp(-b / SIGMA). b is the paper's semi-minor axis of the ellipse through her
position with foci at the other's position and at where the other will be one step
DT_STEP later (the other's own motion shapes the field), less the two body radii (the
paper's pedestrians are points; here they are discs); bodies beyond RANGE are left
out. Forces from behind her (outside
a 2 PHI field of view around her walking direction) are weighted by C_BEHIND.
Walls, pillars and furniture push her away from their nearest surface point with the
paper's border potential U(d) = U0 exp(-d / R_WALL), d the gap between that point and
her disc (sim/humans/walls.py); obstacles farther than WALL_RANGE are left out.
Scalar floats only: it runs per reacting person at every steering step (sim/humans/crowd.py).
"""
from __future__ import annotations

import math

TAU = 0.5
"""Relaxation time toward the preferred velocity (s) (the paper's tau_alpha)."""
V0 = 2.1
"""Strength of the repulsive potential between pedestrians (m^2/s^2) (the paper's V0)."""
SIGMA = 0.3
"""Range of the repulsive potential (m) (the paper's sigma)."""
DT_STEP = 2.0
"""Time (s) over which the other's step s = v dt shapes the ellipse (the paper's delta t)."""
PHI = math.radians(100.0)
"""Half the field of view (rad) (the paper's 2 phi = 200 deg)."""
C_BEHIND = 0.5
"""Weight of a force from outside the field of view (the paper's c)."""
RANGE = 3.0
"""Bodies farther than this (m, centre to centre) are ignored (their force is below
V0 / SIGMA * exp(-(RANGE - 1 m) / SIGMA) ~ 9e-3 m/s^2)."""
U0 = 10.0
"""Strength of the border potential (m^2/s^2) (the paper's U0_alpha_B)."""
R_WALL = 0.2
"""Range of the border potential (m) (the paper's R)."""
WALL_RANGE = 2.0
"""Obstacle surfaces farther than this (m) from her centre are ignored (their force is below
U0 / R_WALL * exp(-(WALL_RANGE - 0.25 m) / R_WALL) ~ 8e-3 m/s^2)."""


def repulsion(rx: float, ry: float, ovx: float, ovy: float, radii: float) -> tuple[float, float]:
    """Force per unit mass (m/s^2) on her from another body: ``r`` = her position - its
    position (m), ``ov`` = its velocity (m/s), ``radii`` = the sum of the body radii (m).

    -grad V(b) with 2b = sqrt((|r| + |r - s|)^2 - |s|^2), s = ov DT_STEP:
    grad b = (|r| + |r - s|) / (4 b) (r / |r| + (r - s) / |r - s|).
    """
    sx, sy = ovx * DT_STEP, ovy * DT_STEP
    d, dx, dy = math.hypot(rx, ry), rx - sx, ry - sy
    e = math.hypot(dx, dy)
    a = d + e
    b = 0.5 * math.sqrt(max(a * a - (sx * sx + sy * sy), 0.0))
    if b < 1e-9 or d < 1e-9 or e < 1e-9:
        return 0.0, 0.0
    scale = V0 / SIGMA * math.exp(-(b - radii) / SIGMA) * a / (4.0 * b)
    return scale * (rx / d + dx / e), scale * (ry / d + dy / e)


def wall_push(radius: float, walls) -> tuple[float, float]:
    """Push (m/s^2) on her disc of ``radius`` (m) from ``walls`` = [(outward normal x, y,
    signed distance of her centre (m))] within WALL_RANGE."""
    ax = ay = 0.0
    for nx, ny, distance in walls:
        push = U0 / R_WALL * math.exp(-(distance - radius) / R_WALL)
        ax += push * nx
        ay += push * ny
    return ax, ay


def body_push(x: float, y: float, vx: float, vy: float, radius: float, others) -> tuple[float, float]:
    """Repulsion (m/s^2) on her at (x, y) (m) walking at (vx, vy) (m/s) from ``others`` =
    [(x, y, vx, vy, radius, share)] (m, m/s, m; share, ORCA's, unused here), each weighted
    by her field of view."""
    ax = ay = 0.0
    speed = math.hypot(vx, vy)
    ex, ey = (vx / speed, vy / speed) if speed > 1e-6 else (0.0, 0.0)
    cos_phi = math.cos(PHI)
    for ox, oy, ovx, ovy, oradius, _ in others:
        if (x - ox) ** 2 + (y - oy) ** 2 > RANGE * RANGE:
            continue
        fx, fy = repulsion(x - ox, y - oy, ovx, ovy, radius + oradius)
        magnitude = math.hypot(fx, fy)
        # the force points away from the other: seen ahead when e . (-f) >= |f| cos(phi)
        weight = 1.0 if speed <= 1e-6 or -(ex * fx + ey * fy) >= magnitude * cos_phi else C_BEHIND
        ax += weight * fx
        ay += weight * fy
    return ax, ay


def relaxation(vx: float, vy: float, preferred: tuple[float, float]) -> tuple[float, float]:
    """Her acceleration (m/s^2) toward ``preferred`` (m/s) from (vx, vy) (m/s)."""
    return (preferred[0] - vx) / TAU, (preferred[1] - vy) / TAU
