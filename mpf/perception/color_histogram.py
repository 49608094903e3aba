"""Colour-histogram appearance descriptor: joint HSV histograms of the upper and lower
halves of the box (roughly clothes top and bottom), concatenated and L2-normalised."""
from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from mpf.perception.boxes import as_boxes, crop_resize

HSV_RANGES = [0, 180, 0, 256, 0, 256]
"""OpenCV 8-bit HSV value ranges: hue 0-179, saturation and value 0-255."""


@dataclass(frozen=True)
class ColorHistogramConfig:
    """Bins and crop size of the HSV histogram descriptor."""

    bins: tuple[int, int, int] = field(default=(8, 4, 4), metadata=dict(
        doc="histogram bins of hue, saturation and value", range=(1, 64)))
    crop_size: tuple[int, int] = field(default=(32, 64), metadata=dict(
        doc="crop (width, height) the box is resized to before counting", unit="px", range=(2, 512)))


class ColorHistogramDescriptor:
    """(K, 2 * prod(bins)) float32 unit rows: [upper-half histogram, lower-half histogram]."""

    def __init__(self, cfg: ColorHistogramConfig):
        self.cfg = cfg
        self.dim = 2 * int(np.prod(cfg.bins))

    def extract(self, image: np.ndarray, boxes: np.ndarray) -> np.ndarray:
        """(H, W, 3) uint8 RGB image, (K, 4) boxes px -> (K, dim) float32 unit rows."""
        crops = crop_resize(image, as_boxes(boxes), self.cfg.crop_size)
        out = np.zeros((len(crops), self.dim), dtype=np.float32)
        half = self.cfg.crop_size[1] // 2
        for k, crop in enumerate(crops):
            hsv = cv2.cvtColor(crop, cv2.COLOR_RGB2HSV)
            halves = [cv2.calcHist([part], [0, 1, 2], None, list(self.cfg.bins), HSV_RANGES).ravel()
                      for part in (hsv[:half], hsv[half:])]
            out[k] = np.concatenate([h / max(h.sum(), 1.0) for h in halves])
        norms = np.linalg.norm(out, axis=1, keepdims=True)
        return out / np.maximum(norms, np.finfo(np.float32).tiny)
