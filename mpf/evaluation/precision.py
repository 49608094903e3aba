"""The paper's precision measure: the share of frames whose estimated target-box centre
lies within a pixel threshold of the ground-truth target box's centre.

Per frame the centre error is
- the distance (px) between the two box centres when the target is in view (it has a
  ground-truth box) and the pipeline reports a target;
- infinite (a failure at every threshold) when the target is in view and no target is
  reported, or when a target is reported while the true target is not in view;
- zero (correct at every threshold) when the target is not in view and none is reported.
The curve is evaluated at the integer thresholds 0..100 px (error <= threshold). The
paper does not define its "average precision"; ours is the mean of the curve over the
thresholds 1..100 px of the evaluated image (the area under the curve, normalised), in
[0, 1], not scaled to the image size: with no defined range in the paper there is none to
scale (1..100 px at 640 px wide is 2..200 px at the paper's 1280).

The paper's thresholds are pixels of its 1280x720 images (PAPER_IMAGE_SIZE); at another
image width the same share of the image is ``paper_threshold(width)`` px (25 px at 640).
"""
from __future__ import annotations

import math

import numpy as np

THRESHOLDS_PX = np.arange(0, 101)
"""Thresholds of the precision curve (px)."""
AT_PX = 50
"""The threshold the paper reports precision at (px; of its 1280x720 images, see paper_threshold)."""
PAPER_IMAGE_SIZE = (1280, 720)
"""Width and height (px) of the paper's images."""


def paper_threshold(width: int) -> float:
    """AT_PX scaled from the paper's image width to an image ``width`` px wide (px)."""
    return AT_PX * width / PAPER_IMAGE_SIZE[0]


def centre(box: np.ndarray) -> np.ndarray:
    """(2,) centre (u, v) px of a [u_tl, v_tl, u_br, v_br] box."""
    return np.array([(box[0] + box[2]) / 2, (box[1] + box[3]) / 2], float)


def centre_error(estimate: np.ndarray | None, truth: np.ndarray | None) -> float:
    """One frame's centre error (px) under the rules above; None means no box."""
    if truth is None:
        return 0.0 if estimate is None else math.inf
    if estimate is None:
        return math.inf
    return float(np.linalg.norm(centre(estimate) - centre(truth)))


def precision_curve(errors: np.ndarray, thresholds: np.ndarray = THRESHOLDS_PX) -> np.ndarray:
    """(T,) share of the (N,) per-frame errors within each threshold (0 for no frames)."""
    errors = np.asarray(errors, float).reshape(-1)
    if errors.size == 0:
        return np.zeros(len(thresholds))
    return (errors[:, None] <= np.asarray(thresholds, float)[None, :]).mean(axis=0)


def average_precision(curve: np.ndarray) -> float:
    """Mean of a THRESHOLDS_PX curve over 1..100 px."""
    return float(np.mean(np.asarray(curve)[1:101]))
