"""FrameTruth: what the oracle detector reads instead of the pixels."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.groundtruth import PersonView


@dataclass(frozen=True)
class FrameTruth:
    """Ground truth of one frame for N people (index k in every field is person k).

    labels     : (H, W) int, person index per pixel, -1 elsewhere.
    views      : N PersonViews (visible box [u_tl, v_tl, u_br, v_br] px or None,
                 visible fraction, pixel count).
    keypoints  : (N, 3, 3) float, rows (u px, v px, depth m) of neck, left ankle,
                 right ankle (mpf.types.KEYPOINT_NAMES order); depth <= 0 is behind
                 the camera.
    full_boxes : optional N unoccluded, unclipped person boxes (px) or None each, the
                 extent the detector's box leans toward; None when not known.
    """

    labels: np.ndarray
    views: tuple[PersonView, ...]
    keypoints: np.ndarray
    full_boxes: tuple[np.ndarray | None, ...] | None = None

    def __post_init__(self):
        n = len(self.views)
        if np.ndim(self.labels) != 2:
            raise ValueError(f"labels must be (H, W), got shape {np.shape(self.labels)}")
        if np.shape(self.keypoints) != (n, 3, 3):
            raise ValueError(f"keypoints must be ({n}, 3, 3) for {n} views, got {np.shape(self.keypoints)}")
        if self.full_boxes is not None and len(self.full_boxes) != n:
            raise ValueError(f"full_boxes has {len(self.full_boxes)} entries for {n} views")

    @property
    def height(self) -> int:
        """Image height (px)."""
        return self.labels.shape[0]

    @property
    def width(self) -> int:
        """Image width (px)."""
        return self.labels.shape[1]
