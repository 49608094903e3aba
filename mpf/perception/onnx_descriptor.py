"""The sim_reid appearance descriptor: an ONNX re-ID net run by onnxruntime on the CPU.

Crops are clipped to the image, resized to the net's input (64x128 for the shipped
model) and standardised with ImageNet mean/std in RGB, exactly as in training; the
graph returns L2-normalised rows. onnxruntime is imported when a descriptor is built,
never when this module is imported; torch is not needed at all.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from mpf.configio import ConfigError
from mpf.perception.boxes import as_boxes, crop_resize, imagenet_normalise

MODELS_DIR = Path(__file__).parent / "models"
SHIPPED_MODEL = MODELS_DIR / "sim_reid.onnx"
"""The model trained on the simulator's people (card: models/sim_reid.md)."""


@dataclass(frozen=True)
class SimReidConfig:
    """Settings of the onnxruntime re-ID descriptor."""

    model_path: str | None = field(default=None, metadata=dict(
        doc="ONNX file: (N, 3, H, W) ImageNet-normalised RGB crops -> (N, D) rows; "
            "null = the shipped mpf/perception/models/sim_reid.onnx (trained on simulated people)"))
    threads: int = field(default=1, metadata=dict(doc="onnxruntime intra-op CPU threads", range=(1, 64)))


def require_onnxruntime() -> Any:
    """The onnxruntime module, or an ImportError saying what to install."""
    try:
        import onnxruntime
    except ImportError:
        raise ImportError("the sim_reid descriptor needs onnxruntime: pip install onnxruntime") from None
    return onnxruntime


def _session(path: Path, threads: int) -> Any:
    """An onnxruntime CPU session of ``path``; a missing or unloadable file is one ConfigError line."""
    if not path.is_file():
        raise ConfigError(str(path), "", "sim_reid ONNX model not found")
    ort = require_onnxruntime()
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = threads
    opts.inter_op_num_threads = 1
    opts.log_severity_level = 3
    try:
        return ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
    except Exception as exc:  # onnxruntime raises its own kinds for corrupt or foreign files
        reason = " ".join(str(exc).split())[:200]
        raise ConfigError(str(path), "", f"not a loadable ONNX model ({type(exc).__name__}: {reason})") from None


class OnnxDescriptor:
    """(K, D) float32 L2-normalised rows of an ONNX re-ID net over a frame's boxes.

    The crop size (width, height) comes from the model's input shape (N, 3, H, W).
    """

    def __init__(self, cfg: SimReidConfig):
        path = Path(cfg.model_path).expanduser() if cfg.model_path is not None else SHIPPED_MODEL
        self._session = _session(path, cfg.threads)
        inputs, outputs = self._session.get_inputs(), self._session.get_outputs()
        shape, out_shape = inputs[0].shape, outputs[0].shape
        if (len(inputs) != 1 or len(shape) != 4 or shape[1] != 3 or not all(isinstance(s, int) for s in shape[2:])
                or len(out_shape) != 2 or not isinstance(out_shape[1], int)):
            raise ConfigError(str(path), "", f"needs one input (N, 3, H, W) and output (N, D), "
                              f"got {shape} -> {out_shape}")
        self._input, self._output = inputs[0].name, outputs[0].name
        self.crop_size = (int(shape[3]), int(shape[2]))
        self.dim = int(out_shape[1])

    def extract(self, image: np.ndarray, boxes: np.ndarray) -> np.ndarray:
        """(H, W, 3) uint8 RGB image, (K, 4) boxes [u_tl, v_tl, u_br, v_br] px -> (K, dim)
        float32 unit rows."""
        boxes = as_boxes(boxes)
        if len(boxes) == 0:
            return np.zeros((0, self.dim), dtype=np.float32)
        batch = imagenet_normalise(crop_resize(image, boxes, self.crop_size))
        rows = self._session.run([self._output], {self._input: batch})[0].astype(np.float32)
        norms = np.linalg.norm(rows, axis=1, keepdims=True)
        return rows / np.maximum(norms, np.finfo(np.float32).tiny)
