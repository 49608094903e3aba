"""Textured visual meshes for arena solids: boxes and cylinders centred at the origin.

Texture coordinates are in metres along each face (u horizontal, v up from the bottom
of the solid; top and bottom faces use x, y); the material's texrepeat sets the scale.
Each function returns (vertices (N, 3), faces (M, 3) int, texcoords (N, 2)).
"""
from __future__ import annotations

import numpy as np


def box_mesh(hx: float, hy: float, hz: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Box of half sizes (m) with 4 vertices per face, faces wound counter-clockwise outside."""
    h = np.array([hx, hy, hz])
    verts, uvs = [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            # in-plane axes (a, b) with a x b along the outward normal
            a, b = [(1, 2), (2, 0), (0, 1)][axis]
            if sign < 0:
                a, b = b, a
            quad = []
            for ca, cb in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = np.zeros(3)
                p[axis], p[a], p[b] = sign * h[axis], ca * h[a], cb * h[b]
                quad.append(p)
            verts.extend(quad)
            uvs.extend(_face_uv(p, axis, h) for p in quad)
    faces = [[4 * f, 4 * f + 1, 4 * f + 2] for f in range(6)] + [[4 * f, 4 * f + 2, 4 * f + 3] for f in range(6)]
    return np.array(verts), np.array(faces), np.array(uvs)


def _face_uv(p: np.ndarray, axis: int, h: np.ndarray) -> tuple[float, float]:
    if axis == 2:
        return p[0] + h[0], p[1] + h[1]
    horizontal = 1 - axis  # x faces run along y, y faces along x
    return p[horizontal] + h[horizontal], p[2] + h[2]


def cylinder_mesh(radius: float, half_height: float, sides: int = 20) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vertical cylinder (m): a side wall with a duplicated seam plus two flat caps."""
    t = np.linspace(0.0, 2.0 * np.pi, sides + 1)
    ring = np.stack([radius * np.cos(t), radius * np.sin(t)], axis=1)
    lo = np.column_stack([ring, np.full(sides + 1, -half_height)])
    hi = np.column_stack([ring, np.full(sides + 1, half_height)])
    side_uv_u = radius * t
    verts = [lo, hi]
    uvs = [np.column_stack([side_uv_u, np.zeros(sides + 1)]),
           np.column_stack([side_uv_u, np.full(sides + 1, 2 * half_height)])]
    i = np.arange(sides)
    n = sides + 1
    faces = [np.column_stack([i, i + 1, n + i + 1]), np.column_stack([i, n + i + 1, n + i])]
    for k, z in enumerate((-half_height, half_height)):
        base = 2 * n + k * (sides + 1)
        cap = np.vstack([[0.0, 0.0, z], np.column_stack([ring[:-1], np.full(sides, z)])])
        verts.append(cap)
        uvs.append(cap[:, :2] + radius)
        j = np.arange(sides)
        nxt = (j + 1) % sides
        tri = np.column_stack([np.zeros(sides, int), 1 + j, 1 + nxt]) if z > 0 else \
            np.column_stack([np.zeros(sides, int), 1 + nxt, 1 + j])
        faces.append(base + tri)
    return np.vstack(verts), np.vstack(faces).astype(int), np.vstack(uvs)
