"""YOLOX person detector running a user-supplied ONNX model with ONNX Runtime (CPU).

The model is the YOLOX demo export: input ``(1, 3, H_in, W_in)`` float32 pixel values
0-255 (no mean/std), letterboxed top-left with pad value 114; output
``(1, N, 5 + classes)`` rows ``[x, y, w, h, objectness, class scores...]`` over the
anchors of strides 8, 16 and 32 in that order, each grid row-major. Objectness and
class scores are already sigmoid probabilities in the export; the box is either raw
(``decoded_in_graph: false``, the default export) or already decoded to input pixels
``[cx, cy, w, h]``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import cv2
import numpy as np

from mpf.configio import ConfigError

from mpf.perception.boxes import clip_boxes, nms
from mpf.types import Detection

STRIDES = (8, 16, 32)
PAD_VALUE = 114


@dataclass(frozen=True)
class YoloxConfig:
    """ONNX YOLOX detector settings (paper: YOLOX-s, 640 x 640, person score > 0.7)."""

    model_path: str | None = field(default=None, metadata=dict(
        doc="path of the YOLOX .onnx model file (required when this detector is used)"))
    input_size: tuple[int, int] = field(default=(640, 640), metadata=dict(
        doc="model input (height, width)", unit="px", range=(32, 4096)))
    channel_order: Literal["bgr", "rgb"] = field(default="bgr", metadata=dict(
        doc="channel order the model was trained on (official YOLOX models: bgr)"))
    decoded_in_graph: bool = field(default=False, metadata=dict(
        doc="the export already decodes boxes to input pixels [cx, cy, w, h]"))
    person_class: int = field(default=0, metadata=dict(
        doc="class index of person (COCO: 0)", range=(0, None)))
    score_threshold: float = field(default=0.7, metadata=dict(
        doc="keep boxes with objectness * person score above this", range=(0.0, 1.0)))
    nms_iou: float = field(default=0.45, metadata=dict(
        doc="NMS suppresses boxes overlapping a better one by more than this IoU", range=(0.0, 1.0)))
    threads: int = field(default=1, metadata=dict(
        doc="ONNX Runtime intra-op threads", range=(1, 64)))

    def __post_init__(self):
        if any(side % STRIDES[-1] for side in self.input_size):
            raise ValueError(f"input_size {self.input_size} must be multiples of {STRIDES[-1]} px")


def letterbox(image: np.ndarray, input_size: tuple[int, int]) -> tuple[np.ndarray, float]:
    """Resize keeping aspect into ``input_size`` = (height, width), top-left, pad 114.

    Returns the (H_in, W_in, 3) uint8 image and the scale r: input px = r * image px.
    """
    in_h, in_w = input_size
    r = min(in_h / image.shape[0], in_w / image.shape[1])
    new_w, new_h = int(image.shape[1] * r), int(image.shape[0] * r)
    out = np.full((in_h, in_w, 3), PAD_VALUE, dtype=np.uint8)
    out[:new_h, :new_w] = cv2.resize(image, (new_w, new_h), interpolation=cv2.INTER_LINEAR)
    return out, r


def preprocess(image: np.ndarray, cfg: YoloxConfig) -> tuple[np.ndarray, float]:
    """(H, W, 3) uint8 RGB -> ((1, 3, H_in, W_in) float32 model input, letterbox scale r)."""
    boxed, r = letterbox(image, cfg.input_size)
    if cfg.channel_order == "bgr":
        boxed = boxed[:, :, ::-1]
    return np.ascontiguousarray(boxed.transpose(2, 0, 1)[None], dtype=np.float32), r


def anchor_grid(input_size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Anchor cells of strides 8/16/32: ((N, 2) grid (x, y) cell indices, (N, 1) strides px)."""
    grids, strides = [], []
    for stride in STRIDES:
        rows, cols = input_size[0] // stride, input_size[1] // stride
        ys, xs = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
        grids.append(np.stack([xs.ravel(), ys.ravel()], axis=1))
        strides.append(np.full((rows * cols, 1), stride))
    return np.concatenate(grids).astype(np.float64), np.concatenate(strides).astype(np.float64)


def decode(raw: np.ndarray, input_size: tuple[int, int]) -> np.ndarray:
    """Raw head rows (N, 5 + C) -> rows with boxes decoded to input px [cx, cy, w, h].

    xy = (out_xy + grid) * stride, wh = exp(out_wh) * stride.
    """
    grid, stride = anchor_grid(input_size)
    if len(raw) != len(grid):
        raise ValueError(f"YOLOX output has {len(raw)} anchors; input {input_size} "
                         f"needs {len(grid)} (strides {STRIDES})")
    out = raw.astype(np.float64)
    out[:, :2] = (out[:, :2] + grid) * stride
    out[:, 2:4] = np.exp(out[:, 2:4]) * stride
    return out


def people_boxes(rows: np.ndarray, r: float, cfg: YoloxConfig) -> tuple[np.ndarray, np.ndarray]:
    """Decoded rows (N, 5 + C) in input px -> ((M, 4) person boxes in image px, (M,) scores).

    Score = objectness * person class score; threshold, NMS (best first), then undo the
    letterbox. Only one class is kept, so class-aware NMS is plain NMS over its boxes.
    """
    scores = rows[:, 4] * rows[:, 5 + cfg.person_class]
    rows, scores = rows[scores > cfg.score_threshold], scores[scores > cfg.score_threshold]
    half = rows[:, 2:4] / 2.0
    boxes = np.concatenate([rows[:, :2] - half, rows[:, :2] + half], axis=1) / r
    keep = nms(boxes, scores, cfg.nms_iou)
    return boxes[keep], scores[keep]


class YoloxOnnxDetector:
    """Person boxes from a YOLOX ONNX model; ``detect`` is one forward pass per frame."""

    def __init__(self, cfg: YoloxConfig):
        if cfg.model_path is None:
            raise ValueError("YOLOX detector needs model_path (a YOLOX .onnx file)")
        path = Path(cfg.model_path).expanduser()
        if not path.is_file():
            raise ConfigError(str(path), "", "YOLOX model file not found")
        try:
            import onnxruntime as ort
        except ImportError:
            raise ImportError("the YOLOX detector needs ONNX Runtime: pip install onnxruntime") from None
        options = ort.SessionOptions()
        options.intra_op_num_threads = cfg.threads
        options.inter_op_num_threads = 1
        self.cfg = cfg
        try:
            self._session = ort.InferenceSession(str(path), sess_options=options,
                                                 providers=["CPUExecutionProvider"])
        except Exception as exc:  # onnxruntime raises its own exception types for bad files
            reason = " ".join(str(exc).split())[:200]
            raise ConfigError(str(path), "", f"not a loadable ONNX model ({reason})") from None
        model_input = self._session.get_inputs()[0]
        static = [d for d in model_input.shape[2:] if isinstance(d, int)]
        if len(static) == 2 and tuple(static) != tuple(cfg.input_size):
            raise ConfigError(str(path), "", f"model input is (height, width) {tuple(static)}, "
                              f"config input_size is {tuple(cfg.input_size)}")
        self._input_name = model_input.name

    def detect(self, image: np.ndarray) -> list[Detection]:
        """(H, W, 3) uint8 RGB -> person detections, boxes clipped to the image (px)."""
        blob, r = preprocess(image, self.cfg)
        raw = self._session.run(None, {self._input_name: blob})[0][0]
        rows = raw.astype(np.float64) if self.cfg.decoded_in_graph else decode(raw, self.cfg.input_size)
        boxes, scores = people_boxes(rows, r, self.cfg)
        boxes = clip_boxes(boxes, image.shape[1], image.shape[0])
        return [Detection(box=box, score=float(score)) for box, score in zip(boxes, scores)]
