"""Which person the pipeline's target is: the best-overlapping ground-truth box."""
from __future__ import annotations

import numpy as np

from mpf.tracker.geometry import iou_matrix

MIN_IOU = 0.3
"""Least IoU between the target track's box and a person's visible box to name them."""


def identify(box: np.ndarray | None, boxes: list[np.ndarray | None]) -> int | None:
    """Index of the person whose visible box (None = not in view) best overlaps ``box``
    [u_tl, v_tl, u_br, v_br] px, if that IoU is >= MIN_IOU."""
    if box is None:
        return None
    visible = [(i, b) for i, b in enumerate(boxes) if b is not None]
    if not visible:
        return None
    ious = iou_matrix(np.asarray(box, float)[None], np.array([b for _, b in visible]))[0]
    best = int(np.argmax(ious))
    return visible[best][0] if ious[best] >= MIN_IOU else None
