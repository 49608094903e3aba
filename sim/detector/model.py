"""Per-person pieces of the detector noise model: detectability, misses, scores, boxes.

Boxes are (4,) float arrays [u_tl, v_tl, u_br, v_br] in pixels; ``scale`` converts the
config's pixel sizes to the image (config.px_scale).
"""
from __future__ import annotations

import numpy as np

from sim.detector.config import DetectorNoise
from sim.groundtruth import PersonView

MIN_BOX_PX = 2.0
"""Smallest width and height (px) of an output box."""


def detectable(view: PersonView, cfg: DetectorNoise, scale: float) -> bool:
    """Whether the detector can see the person at all (unoccluded enough and tall enough).

    Occlusion is measured on the part of the body inside the image: a detector finds a
    person cut by the image border (the torso filling the view at close range)."""
    if view.box is None:
        return False
    height = view.box[3] - view.box[1]
    return view.unoccluded_fraction >= cfg.min_visible_fraction and height >= cfg.min_height_px * scale


def smallness(height: float, cfg: DetectorNoise, scale: float) -> float:
    """0 for boxes at least small_height_px tall, rising linearly to 1 at min_height_px."""
    span = (cfg.small_height_px - cfg.min_height_px) * scale
    if span <= 0.0:
        return 0.0
    return min(1.0, max(0.0, (cfg.small_height_px * scale - height) / span))


def miss_probability(view: PersonView, cfg: DetectorNoise, scale: float) -> float:
    """p_miss = clip(miss_base + miss_occlusion (1 - f)^2 + miss_small * smallness, 0, 1)."""
    occluded = 1.0 - view.unoccluded_fraction
    small = smallness(view.box[3] - view.box[1], cfg, scale)
    return min(1.0, max(0.0, cfg.miss_base + cfg.miss_occlusion * occluded ** 2 + cfg.miss_small * small))


def mean_score(view: PersonView, cfg: DetectorNoise, scale: float) -> float:
    """score_max - (score_max - score_min) * max(normalised occlusion, smallness)."""
    span = 1.0 - cfg.min_visible_fraction
    occlusion = (1.0 - view.unoccluded_fraction) / span if span > 0.0 else 0.0
    badness = min(1.0, max(occlusion, smallness(view.box[3] - view.box[1], cfg, scale)))
    return cfg.score_max - (cfg.score_max - cfg.score_min) * badness


def extend_toward(visible: np.ndarray, full: np.ndarray | None, share: float,
                  width: int, height: int) -> np.ndarray:
    """The visible box moved ``share`` of the way to the unoccluded box clipped to the image."""
    if full is None or share == 0.0:
        return visible
    full = np.clip(np.asarray(full, dtype=float), 0.0, [width, height, width, height])
    outer = np.concatenate([np.minimum(visible[:2], full[:2]), np.maximum(visible[2:], full[2:])])
    return visible + share * (outer - visible)


def union_box(boxes: list[np.ndarray]) -> np.ndarray:
    """Smallest box containing all ``boxes``."""
    stacked = np.asarray(boxes, dtype=float).reshape(-1, 4)
    return np.concatenate([stacked[:, :2].min(0), stacked[:, 2:].max(0)])


def jittered_box(box: np.ndarray, normals: np.ndarray, jitter: float,
                 width: int, height: int) -> np.ndarray:
    """Each edge plus jitter * box size * normals[i] ((4,) standard normals), then made valid."""
    size = np.array([box[2] - box[0], box[3] - box[1]])
    noisy = box + jitter * np.tile(size, 2) * normals
    return valid_box(noisy, width, height)


def valid_box(box: np.ndarray, width: int, height: int) -> np.ndarray:
    """Edges ordered, clipped to the image and at least MIN_BOX_PX apart, inside the image."""
    out = np.empty(4)
    for axis, limit in ((0, width), (1, height)):
        lo, hi = np.clip(np.sort(box[[axis, axis + 2]]), 0.0, limit)
        if hi - lo < MIN_BOX_PX:
            centre = np.clip(0.5 * (lo + hi), 0.5 * MIN_BOX_PX, limit - 0.5 * MIN_BOX_PX)
            lo, hi = centre - 0.5 * MIN_BOX_PX, centre + 0.5 * MIN_BOX_PX
        out[axis], out[axis + 2] = lo, hi
    return out
