"""Keypoints the detector reports: visible where the person's own pixels show them.

Keypoint arrays are (3, 3) in mpf.types.KEYPOINT_NAMES order (neck, left ankle, right
ankle); input rows are (u px, v px, depth m), output rows (u, v, visible) with u = v =
NaN where not visible. Pixel (row r, column c) covers [c, c + 1) x [r, r + 1).
"""
from __future__ import annotations

import numpy as np

from sim.humans.body import ANKLE_Z, SHOULDER_Z

FALSE_ANKLE_SPREAD = 0.15
"""Ankle offset from a false box's centre line, as a fraction of its width."""


def keypoint_visible(u: float, v: float, depth: float, labels: np.ndarray,
                     person: int, search: int) -> bool:
    """In front of the camera, inside the image, and ``person``'s label within ``search`` px."""
    height, width = labels.shape
    if not (depth > 0.0 and 0.0 <= u < width and 0.0 <= v < height):
        return False
    col, row = int(u), int(v)
    window = labels[max(row - search, 0):row + search + 1, max(col - search, 0):col + search + 1]
    return bool(np.any(window == person))


def observed_keypoints(projected: np.ndarray, labels: np.ndarray, person: int, search: int,
                       jitter: float, normals: np.ndarray) -> np.ndarray:
    """(3, 3) (u, v, depth) of ``person`` -> (3, 3) (u, v, visible), visible ones plus
    jitter * normals ((3, 2) standard normals) px."""
    out = np.full((3, 3), np.nan)
    out[:, 2] = 0.0
    for k, (u, v, depth) in enumerate(projected):
        if keypoint_visible(u, v, depth, labels, person, search):
            out[k] = (u + jitter * normals[k, 0], v + jitter * normals[k, 1], 1.0)
    return out


def person_shaped_keypoints(box: np.ndarray) -> np.ndarray:
    """(3, 3) visible neck and ankles placed in ``box`` as on a standing person facing the camera
    (false boxes)."""
    u_tl, v_tl, u_br, v_br = box
    centre, w, h = 0.5 * (u_tl + u_br), u_br - u_tl, v_br - v_tl
    neck_v, ankle_v = v_br - SHOULDER_Z * h, v_br - ANKLE_Z * h
    spread = FALSE_ANKLE_SPREAD * w
    return np.array([[centre, neck_v, 1.0],
                     [centre + spread, ankle_v, 1.0],
                     [centre - spread, ankle_v, 1.0]])
