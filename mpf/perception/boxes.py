"""Box helpers shared by the detectors and feature extractors.

Boxes are (K, 4) float arrays ``[u_tl, v_tl, u_br, v_br]`` in pixels (u right, v down);
images are (H, W, 3) uint8 RGB.
"""
from __future__ import annotations

import cv2
import numpy as np

IMAGENET_MEAN = np.array([0.485, 0.456, 0.406], dtype=np.float32)
"""ImageNet per-channel mean, RGB order, for images scaled to [0, 1]."""
IMAGENET_STD = np.array([0.229, 0.224, 0.225], dtype=np.float32)
"""ImageNet per-channel standard deviation, RGB order, for images scaled to [0, 1]."""


def as_boxes(boxes: np.ndarray) -> np.ndarray:
    """Any box array -> (K, 4) float64, raising on a wrong shape."""
    boxes = np.asarray(boxes, dtype=np.float64)
    if boxes.size == 0:
        return boxes.reshape(0, 4)
    if boxes.ndim != 2 or boxes.shape[1] != 4:
        raise ValueError(f"need (K, 4) boxes [u_tl, v_tl, u_br, v_br], got shape {boxes.shape}")
    return boxes


def clip_boxes(boxes: np.ndarray, width: int, height: int) -> np.ndarray:
    """(K, 4) boxes clipped to the image rectangle [0, width] x [0, height] (px)."""
    boxes = as_boxes(boxes)
    return np.clip(boxes, 0.0, [width, height, width, height])


def crop_resize(image: np.ndarray, boxes: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Crops of ``boxes`` resized to ``size`` = (width, height) px -> (K, height, width, 3) uint8.

    Each box is clipped to the image and rounded outward to whole pixels; a box that
    is empty after clipping still yields a crop of at least 1 x 1 px at its nearest
    image pixel, so every box gets a row.
    """
    height, width = image.shape[:2]
    boxes = as_boxes(boxes)
    out = np.empty((len(boxes), size[1], size[0], 3), dtype=np.uint8)
    for k, (u0, v0, u1, v1) in enumerate(boxes):
        x0 = int(np.clip(np.floor(u0), 0, width - 1))
        y0 = int(np.clip(np.floor(v0), 0, height - 1))
        x1 = int(np.clip(np.ceil(u1), x0 + 1, width))
        y1 = int(np.clip(np.ceil(v1), y0 + 1, height))
        out[k] = cv2.resize(image[y0:y1, x0:x1], size, interpolation=cv2.INTER_LINEAR)
    return out


def imagenet_normalise(crops: np.ndarray) -> np.ndarray:
    """(K, H, W, 3) uint8 RGB crops -> (K, 3, H, W) float32 standardised with ImageNet mean/std."""
    scaled = crops.astype(np.float32) / 255.0
    return np.ascontiguousarray(((scaled - IMAGENET_MEAN) / IMAGENET_STD).transpose(0, 3, 1, 2))


def nms(boxes: np.ndarray, scores: np.ndarray, iou_threshold: float) -> np.ndarray:
    """Greedy non-maximum suppression: indices of the kept boxes, best score first.

    boxes : (K, 4) [u_tl, v_tl, u_br, v_br] px; scores : (K,).
    A box is suppressed when its IoU with a higher-scoring kept box exceeds
    ``iou_threshold``.
    """
    boxes = as_boxes(boxes)
    order = np.argsort(-np.asarray(scores, dtype=float), kind="stable")
    areas = np.prod(np.clip(boxes[:, 2:] - boxes[:, :2], 0.0, None), axis=1)
    keep = []
    while len(order):
        best, rest = order[0], order[1:]
        keep.append(best)
        lo = np.maximum(boxes[best, :2], boxes[rest, :2])
        hi = np.minimum(boxes[best, 2:], boxes[rest, 2:])
        inter = np.prod(np.clip(hi - lo, 0.0, None), axis=1)
        union = areas[best] + areas[rest] - inter
        iou = np.divide(inter, union, out=np.zeros_like(inter), where=union > 0)
        order = rest[iou <= iou_threshold]
    return np.asarray(keep, dtype=int)
