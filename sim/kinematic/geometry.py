"""2-D collision geometry of vertical prisms and columns (pure Python floats, no numpy:
these run at every control tick).

A ``Prism`` is an axis-aligned box in its owner's frame: centre (cx, cy), half sizes
(hx, hy) and a height range [z0, z1] (m). Obstacles are columns from the floor to their
top; people are vertical cylinders or capsules.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Prism:
    """Axis-aligned box in a body frame: centre (m), half sizes (m), z range (m, world)."""

    cx: float
    cy: float
    hx: float
    hy: float
    z0: float
    z1: float

    @property
    def bound(self) -> float:
        """Radius (m) of the body-frame circle about the origin that holds the prism."""
        return math.hypot(abs(self.cx) + self.hx, abs(self.cy) + self.hy)


@dataclass(frozen=True)
class Column:
    """A person's collision shape: vertical cylinder (flat ends) or capsule of radius r.

    z0, z1 (m): the cylinder's ends, or the capsule's segment ends (the capsule reaches
    r below z0 and above z1).
    """

    radius: float
    z0: float
    z1: float
    capsule: bool


def box_point_distance(px: float, py: float, hx: float, hy: float) -> float:
    """Distance (m) from (px, py) to the box |x| <= hx, |y| <= hy (0 inside)."""
    dx = abs(px) - hx
    dy = abs(py) - hy
    if dx <= 0.0:
        return max(dy, 0.0)
    if dy <= 0.0:
        return dx
    return math.hypot(dx, dy)


def z_gap(a0: float, a1: float, b0: float, b1: float) -> float:
    """Gap (m) between the intervals [a0, a1] and [b0, b1] (0 when they overlap)."""
    return max(b0 - a1, a0 - b1, 0.0)


def prism_touches_column(prism: Prism, px: float, py: float, column: Column) -> bool:
    """Whether ``column`` standing at (px, py) (prism's frame) penetrates ``prism``."""
    d = box_point_distance(px - prism.cx, py - prism.cy, prism.hx, prism.hy)
    gap = z_gap(prism.z0, prism.z1, column.z0, column.z1)
    if column.capsule:
        return d * d + gap * gap < column.radius * column.radius
    return gap <= 0.0 and d < column.radius


def boxes_overlap(a: tuple[float, float, float, float, float, float],
                  b: tuple[float, float, float, float, float, float]) -> bool:
    """Separating-axis test of two oriented rectangles (cx, cy, hx, hy, cos yaw, sin yaw)."""
    ax, ay, ahx, ahy, ac, as_ = a
    bx, by, bhx, bhy, bc, bs = b
    dx, dy = bx - ax, by - ay
    for ux, uy in ((ac, as_), (-as_, ac), (bc, bs), (-bs, bc)):
        reach_a = ahx * abs(ac * ux + as_ * uy) + ahy * abs(-as_ * ux + ac * uy)
        reach_b = bhx * abs(bc * ux + bs * uy) + bhy * abs(-bs * ux + bc * uy)
        if abs(dx * ux + dy * uy) >= reach_a + reach_b:
            return False
    return True
