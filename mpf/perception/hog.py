"""OpenCV HOG + linear SVM people detector (Dalal-Triggs): the no-download fallback.

It finds upright people whose box is at least the 64 x 128 px detection window; it
is much weaker than YOLOX. OpenCV 5 moved ``HOGDescriptor`` out of the main package
into opencv_contrib (xobjdetect), so it needs OpenCV 4 (``opencv-python-headless<5``).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from mpf.perception.boxes import clip_boxes, nms
from mpf.types import Detection


@dataclass(frozen=True)
class HogConfig:
    """detectMultiScale settings of the OpenCV default people detector."""

    win_stride: tuple[int, int] = field(default=(8, 8), metadata=dict(
        doc="window step (u, v); multiples of the 8 px cell", unit="px", range=(1, 64)))
    padding: tuple[int, int] = field(default=(8, 8), metadata=dict(
        doc="image padding (u, v) around the search", unit="px", range=(0, 64)))
    scale: float = field(default=1.05, metadata=dict(
        doc="image pyramid scale step", range=(1.01, 2.0)))
    hit_threshold: float = field(default=0.0, metadata=dict(
        doc="SVM margin a window needs to count as a hit (score sigmoid(margin))", range=(-5.0, 5.0)))
    nms_iou: float = field(default=0.45, metadata=dict(
        doc="NMS suppresses boxes overlapping a better one by more than this IoU", range=(0.0, 1.0)))


def _hog_descriptor():
    if not hasattr(cv2, "HOGDescriptor"):
        raise ImportError(f"OpenCV {cv2.__version__} has no HOGDescriptor (OpenCV 5 moved it to "
                          "opencv_contrib): pip install 'opencv-python-headless<5'")
    hog = cv2.HOGDescriptor()
    hog.setSVMDetector(cv2.HOGDescriptor_getDefaultPeopleDetector())
    return hog


class HogDetector:
    """Person boxes from HOG features over an image pyramid; score = sigmoid(SVM margin)."""

    def __init__(self, cfg: HogConfig):
        self.cfg = cfg
        self._hog = _hog_descriptor()

    def detect(self, image: np.ndarray) -> list[Detection]:
        """(H, W, 3) uint8 RGB -> person detections, boxes clipped to the image (px)."""
        rects, margins = self._hog.detectMultiScale(
            image, hitThreshold=self.cfg.hit_threshold, winStride=self.cfg.win_stride,
            padding=self.cfg.padding, scale=self.cfg.scale, groupThreshold=0)
        if len(rects) == 0:
            return []
        rects = np.asarray(rects, dtype=np.float64).reshape(-1, 4)
        scores = 1.0 / (1.0 + np.exp(-np.asarray(margins, dtype=np.float64).reshape(-1)))
        boxes = np.concatenate([rects[:, :2], rects[:, :2] + rects[:, 2:]], axis=1)
        keep = nms(boxes, scores, self.cfg.nms_iou)
        boxes = clip_boxes(boxes[keep], image.shape[1], image.shape[0])
        return [Detection(box=box, score=float(score)) for box, score in zip(boxes, scores[keep])]
