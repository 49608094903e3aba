"""Person detector interface and the config-selected factory."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Protocol

import numpy as np

from mpf.perception.hog import HogConfig, HogDetector
from mpf.perception.yolox import YoloxConfig, YoloxOnnxDetector
from mpf.types import Detection


class Detector(Protocol):
    """Finds people in one frame."""

    def detect(self, image: np.ndarray) -> list[Detection]:
        """(H, W, 3) uint8 RGB -> detections: boxes [u_tl, v_tl, u_br, v_br] px, score in [0, 1]."""
        ...


@dataclass(frozen=True)
class DetectorConfig:
    """Which detector runs, and the settings of each."""

    kind: Literal["yolox", "hog"] = field(default="hog", metadata=dict(
        doc="yolox: ONNX YOLOX model you supply (the paper's); hog: OpenCV HOG people detector, no weights"))
    yolox: YoloxConfig = field(default_factory=YoloxConfig, metadata=dict(doc="used when kind is yolox"))
    hog: HogConfig = field(default_factory=HogConfig, metadata=dict(doc="used when kind is hog"))


def make_detector(cfg: DetectorConfig) -> Detector:
    """The detector ``cfg.kind`` names, built from its sub-config."""
    if cfg.kind == "yolox":
        return YoloxOnnxDetector(cfg.yolox)
    return HogDetector(cfg.hog)
