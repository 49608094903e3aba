"""GRR sample vectors: global descriptor plus three tracking cues.

A sample is ``[descriptor, h / H, min(h / w / 5, 1), min(d / 5, 1)]`` with h, w the box
height and width (px), H the image height (px) and d the planar distance (m). The
reference code divides h by 720 at 1280x720; dividing by the actual image height gives
the same value at any 16:9 resolution (640x360 included).
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from mpf.reid.candidate import Candidate

ASPECT_SCALE = 5.0
"""Box aspect ratio h / w that maps to 1 (reference code)."""

DISTANCE_SCALE = 5.0
"""Distance (m) that maps to 1 (reference code)."""

TRACKING_CUES = 3
"""Trailing entries of a sample after the descriptor: height, aspect, distance."""


def sample_features(candidates: Sequence[Candidate], image_height: int) -> np.ndarray:
    """(K, D + 3) float64 samples of K >= 1 candidates whose appearance is a (D,) descriptor."""
    if image_height <= 0:
        raise ValueError(f"image height must be positive, got {image_height}")
    if not candidates:
        raise ValueError("sample features need at least one candidate")
    descriptors = np.stack([np.asarray(c.appearance, dtype=np.float64) for c in candidates])
    if descriptors.ndim != 2:
        raise ValueError(f"GRR needs (D,) descriptors per candidate, got shape {descriptors.shape[1:]}")
    boxes = np.stack([np.asarray(c.box, dtype=np.float64) for c in candidates])
    heights = boxes[:, 3] - boxes[:, 1]
    widths = np.maximum(boxes[:, 2] - boxes[:, 0], 1e-6)
    distances = np.array([c.distance for c in candidates])
    cues = np.stack([heights / image_height,
                     np.minimum(heights / widths / ASPECT_SCALE, 1.0),
                     np.minimum(distances / DISTANCE_SCALE, 1.0)], axis=1)
    return np.concatenate([descriptors, cues], axis=1)


def split_sample(samples: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(K, D + 3) samples -> ((K, D) descriptors, (K, 3) cues: height, aspect, distance)."""
    return samples[:, :-TRACKING_CUES], samples[:, -TRACKING_CUES:]
