"""Closed, UV-mapped meshes of revolution for the procedural people.

Every body part is a "lathe": rings of an elliptical (or, with 4 segments, rectangular)
cross-section stacked along the local z axis, closed by a pole vertex at each end, so
it always has volume (MuJoCo rejects flat meshes). UV layout: u runs around the part
(u = 0.5 faces local +x, the seam is at the back), v runs from the bottom
(``V_MARGIN``) to the top (1 - ``V_MARGIN``) in proportion to z; the margin keeps
linear texture filtering from wrapping the top row onto the bottom one.
"""
from __future__ import annotations

import math

import numpy as np
import trimesh

V_MARGIN = 0.01


def lathe(z, rx, ry, segments: int, z_bottom: float | None = None,
          z_top: float | None = None, box: bool = False) -> trimesh.Trimesh:
    """A closed mesh of revolution along local z.

    z, rx, ry : (R,) ring heights (increasing, m) and x / y semi-axes (m), R >= 2.
    segments  : number of faces around; with ``box`` (4 segments) the rings are
                rectangles of half-sizes rx, ry instead of ellipses.
    z_bottom, z_top : heights of the end poles (m); default: flat caps at the end rings.
    Returns a trimesh whose ``visual.uv`` holds (V, 2) texture coordinates.
    """
    z, rx, ry = (np.asarray(a, dtype=float) for a in (z, rx, ry))
    if z.ndim != 1 or len(z) < 2 or np.any(np.diff(z) <= 0):
        raise ValueError("lathe needs at least two rings with increasing z")
    if box:
        segments, scale, offset = 4, math.sqrt(2.0), math.pi / 4
    else:
        scale, offset = 1.0, 0.0
    z0 = z[0] if z_bottom is None else z_bottom
    z1 = z[-1] if z_top is None else z_top
    span = z1 - z0
    n, rings = segments, len(z)
    phi = -math.pi + offset + 2.0 * math.pi * np.arange(n + 1) / n  # seam at the back
    ring_xyz = np.stack([
        (scale * rx[:, None]) * np.cos(phi)[None, :],
        (scale * ry[:, None]) * np.sin(phi)[None, :],
        np.repeat(z[:, None], n + 1, axis=1),
    ], axis=-1).reshape(-1, 3)
    u = np.tile(np.arange(n + 1) / n, rings)
    v = V_MARGIN + (1.0 - 2.0 * V_MARGIN) * np.repeat((z - z0) / span, n + 1)
    verts = np.vstack([ring_xyz, [[0.0, 0.0, z0]], [[0.0, 0.0, z1]]])
    uv = np.vstack([np.stack([u, v], axis=1), [[0.5, V_MARGIN]], [[0.5, 1.0 - V_MARGIN]]])
    bottom, top = len(ring_xyz), len(ring_xyz) + 1

    faces = []
    for i in range(rings - 1):
        for j in range(n):
            a = i * (n + 1) + j
            b, c = a + 1, a + n + 1
            faces += [(a, b, c + 1), (a, c + 1, c)]
    last = (rings - 1) * (n + 1)
    for j in range(n):
        faces.append((bottom, j + 1, j))
        faces.append((top, last + j, last + j + 1))
    visual = trimesh.visual.TextureVisuals(uv=uv)
    return trimesh.Trimesh(vertices=verts, faces=np.asarray(faces), visual=visual,
                           process=False)


def block(center, half_size) -> trimesh.Trimesh:
    """A UV-mapped box (m): ``center`` (3,), ``half_size`` (3,) along x, y, z."""
    cx, cy, cz = center
    hx, hy, hz = half_size
    mesh = lathe([cz - hz, cz + hz], [hx, hx], [hy, hy], 4, box=True)
    mesh.vertices[:, :2] += [cx, cy]
    return mesh
