"""False person boxes: person-shaped boxes placed where no person is."""
from __future__ import annotations

import cv2
import numpy as np

from sim.detector.config import DetectorNoise

PLACEMENT_ATTEMPTS = 20
"""Tries to place one false box clear of people before giving it up."""


def person_share(integral: np.ndarray, box: np.ndarray) -> float:
    """Share of the pixels under ``box`` (rounded to whole pixels) that belong to people.

    integral : (H + 1, W + 1) summed-area table of the person mask.
    """
    c0, r0 = int(np.floor(box[0])), int(np.floor(box[1]))
    c1, r1 = int(np.ceil(box[2])), int(np.ceil(box[3]))
    area = (c1 - c0) * (r1 - r0)
    inside = integral[r1, c1] - integral[r0, c1] - integral[r1, c0] + integral[r0, c0]
    return float(inside) / area if area > 0 else 1.0


def false_boxes(labels: np.ndarray, cfg: DetectorNoise, scale: float,
                rng: np.random.Generator) -> list[tuple[np.ndarray, float]]:
    """A Poisson(false_positive_rate) number of (box px, score) pairs clear of people.

    labels : (H, W) int person index per pixel, -1 elsewhere. Each box has a height
    uniform in fp_height_px * scale (at most the image height) and height / width uniform
    in fp_aspect (width at most the image width), a uniform position inside the image,
    and at most fp_max_overlap of its pixels on people; a box with no such position in
    PLACEMENT_ATTEMPTS tries is dropped.
    """
    height, width = labels.shape
    count = int(rng.poisson(cfg.false_positive_rate))
    if count == 0:
        return []
    integral = cv2.integral((labels >= 0).astype(np.uint8))
    h_lo, h_hi = cfg.fp_height_px
    out = []
    for _ in range(count):
        score = float(rng.uniform(*cfg.fp_score))
        for _ in range(PLACEMENT_ATTEMPTS):
            h = min(rng.uniform(h_lo * scale, h_hi * scale), height)
            w = min(h / rng.uniform(*cfg.fp_aspect), width)
            u0, v0 = rng.uniform(0.0, width - w), rng.uniform(0.0, height - h)
            box = np.array([u0, v0, u0 + w, v0 + h])
            if person_share(integral, box) <= cfg.fp_max_overlap:
                out.append((box, score))
                break
    return out
