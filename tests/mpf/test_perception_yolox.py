"""YOLOX ONNX detector: letterbox, decoding, score/NMS and the inverse letterbox.

Neither the ``onnx`` package nor an ONNX exporter is installed here, so the test writes
a tiny ONNX model itself (protobuf wire format, ``_onnx_model``): output = a constant
head tensor we choose + 0 * mean(input), so every decoded box is known exactly.
"""
from __future__ import annotations


import numpy as np
import pytest

from mpf.configio import ConfigError

from mpf.perception.detector import DetectorConfig, make_detector
from mpf.perception.yolox import (PAD_VALUE, YoloxConfig, YoloxOnnxDetector, anchor_grid, decode,
                                  letterbox, preprocess)

pytest.importorskip("onnxruntime")

INPUT = (64, 96)          # model (height, width): grids 8x12, 4x6, 2x3 -> 126 anchors
IMAGE_HW = (80, 150)      # letterbox scale r = min(64/80, 96/150) = 0.64
R = 0.64
CLASSES = 2


# --- minimal ONNX protobuf writer -------------------------------------------------
def _varint(n: int) -> bytes:
    out = bytearray()
    while True:
        byte, n = n & 0x7F, n >> 7
        out.append(byte | (0x80 if n else 0))
        if not n:
            return bytes(out)


def _int(field: int, n: int) -> bytes:
    return _varint(field << 3) + _varint(n)


def _bytes(field: int, payload: bytes | str) -> bytes:
    payload = payload.encode() if isinstance(payload, str) else payload
    return _varint(field << 3 | 2) + _varint(len(payload)) + payload


def _tensor(name: str, array: np.ndarray) -> bytes:
    dims = b"".join(_int(1, d) for d in array.shape)
    return dims + _int(2, 1) + _bytes(8, name) + _bytes(9, array.astype("<f4").tobytes())


def _value_info(name: str, shape: tuple[int, ...]) -> bytes:
    dims = b"".join(_bytes(1, _int(1, d)) for d in shape)
    tensor_type = _int(1, 1) + _bytes(2, dims)
    return _bytes(1, name) + _bytes(2, _bytes(1, tensor_type))


def _node(op: str, inputs: list[str], output: str, attrs: bytes = b"") -> bytes:
    return b"".join(_bytes(1, i) for i in inputs) + _bytes(2, output) + _bytes(4, op) + attrs


def _onnx_model(head: np.ndarray, input_hw: tuple[int, int]) -> bytes:
    """ONNX model: images (1, 3, H, W) -> output = head + 0 * mean(images)."""
    keepdims0 = _bytes(5, _bytes(1, "keepdims") + _int(3, 0) + _int(20, 2))
    graph = (_bytes(1, _node("ReduceMean", ["images"], "m", keepdims0))
             + _bytes(1, _node("Mul", ["m", "zero"], "z"))
             + _bytes(1, _node("Add", ["head", "z"], "output"))
             + _bytes(2, "tiny_yolox")
             + _bytes(5, _tensor("head", head)) + _bytes(5, _tensor("zero", np.zeros(())))
             + _bytes(11, _value_info("images", (1, 3) + input_hw))
             + _bytes(12, _value_info("output", head.shape)))
    return _int(1, 8) + _bytes(8, _bytes(2, b"") + _int(2, 13)) + _bytes(7, graph)


# --- a head with known boxes ----------------------------------------------------
def _anchor(stride: int, gx: int, gy: int) -> int:
    index = 0
    for s in (8, 16, 32):
        rows, cols = INPUT[0] // s, INPUT[1] // s
        if s == stride:
            return index + gy * cols + gx
        index += rows * cols
    raise ValueError(stride)


# (stride, gx, gy, box in image px, objectness, person score, other-class score)
CASES = [
    (8, 3, 2, [20.0, 15.0, 60.0, 70.0], 0.95, 0.95, 0.1),   # kept, best
    (8, 4, 2, [22.0, 16.0, 61.0, 72.0], 0.90, 0.90, 0.1),   # IoU > 0.45 with the first: suppressed
    (16, 4, 1, [90.0, 10.0, 140.0, 78.0], 0.90, 0.90, 0.0),  # kept, 0.81
    (16, 1, 2, [10.0, 40.0, 40.0, 79.0], 0.80, 0.80, 0.0),   # 0.64 < 0.7: dropped
    (32, 1, 0, [50.0, 5.0, 100.0, 60.0], 0.99, 0.05, 0.99),  # other class: dropped
]
EXPECTED = [([20.0, 15.0, 60.0, 70.0], 0.9025), ([90.0, 10.0, 140.0, 78.0], 0.81)]


def _rows(decoded: bool) -> np.ndarray:
    rows = np.zeros((126, 5 + CLASSES), dtype=np.float32)
    for stride, gx, gy, box, obj, person, other in CASES:
        box = np.asarray(box) * R
        centre, size = (box[:2] + box[2:]) / 2, box[2:] - box[:2]
        xy, wh = (centre, size) if decoded else (centre / stride - [gx, gy], np.log(size / stride))
        rows[_anchor(stride, gx, gy)] = [*xy, *wh, obj, person, other]
    return rows


def _detector(tmp_path, decoded: bool, **kw) -> YoloxOnnxDetector:
    path = tmp_path / "tiny.onnx"
    path.write_bytes(_onnx_model(_rows(decoded)[None], INPUT))
    return YoloxOnnxDetector(YoloxConfig(model_path=str(path), input_size=INPUT,
                                         decoded_in_graph=decoded, **kw))


@pytest.mark.parametrize("decoded", [False, True])
def test_known_boxes_come_back_exactly(tmp_path, decoded):
    image = np.zeros(IMAGE_HW + (3,), dtype=np.uint8)
    dets = _detector(tmp_path, decoded).detect(image)
    assert len(dets) == len(EXPECTED)
    for det, (box, score) in zip(dets, EXPECTED):
        np.testing.assert_allclose(det.box, box, atol=1e-3)
        assert det.score == pytest.approx(score, abs=1e-6)
        assert det.keypoints is None


def test_thresholds_are_configurable(tmp_path):
    image = np.zeros(IMAGE_HW + (3,), dtype=np.uint8)
    loose = _detector(tmp_path, False, score_threshold=0.6, nms_iou=0.95).detect(image)
    assert len(loose) == 4  # the 0.64 box and the overlapping 0.81 box now survive


def test_boxes_are_clipped_to_the_image(tmp_path):
    image = np.zeros((80, 100, 3), dtype=np.uint8)  # r = 0.8: image box = 0.8 * known box
    dets = _detector(tmp_path, False).detect(image)
    np.testing.assert_allclose(dets[0].box, [16.0, 12.0, 48.0, 56.0], atol=1e-3)
    np.testing.assert_allclose(dets[1].box, [72.0, 8.0, 100.0, 62.4], atol=1e-3)


def test_decode_uses_grid_and_stride():
    grid, stride = anchor_grid(INPUT)
    assert len(grid) == 126
    raw = np.zeros((126, 6))
    raw[_anchor(16, 5, 3)] = [0.5, 0.25, np.log(2.0), 0.0, 1.0, 1.0]
    row = decode(raw, INPUT)[_anchor(16, 5, 3)]
    np.testing.assert_allclose(row[:4], [(5.5) * 16, (3.25) * 16, 32.0, 16.0])
    with pytest.raises(ValueError, match="anchors"):
        decode(raw[:-1], INPUT)


def test_letterbox_is_top_left_with_pad_114():
    image = np.full(IMAGE_HW + (3,), 7, dtype=np.uint8)
    boxed, r = letterbox(image, INPUT)
    assert r == pytest.approx(R) and boxed.shape == INPUT + (3,)
    assert (boxed[:51, :96] == 7).all() and (boxed[51:] == PAD_VALUE).all()


@pytest.mark.parametrize("order, first", [("bgr", 3), ("rgb", 1)])
def test_preprocess_channel_order_and_range(order, first):
    image = np.zeros((64, 96, 3), dtype=np.uint8)
    image[..., 0], image[..., 2] = 1, 3
    blob, r = preprocess(image, YoloxConfig(input_size=INPUT, channel_order=order))
    assert blob.shape == (1, 3) + INPUT and blob.dtype == np.float32 and r == 1.0
    assert blob[0, 0, 0, 0] == first  # raw 0-255 values, no mean/std


def test_missing_model_and_size_mismatch(tmp_path):
    missing = tmp_path / "nope.onnx"
    with pytest.raises(ConfigError, match="nope.onnx"):
        make_detector(DetectorConfig(kind="yolox", yolox=YoloxConfig(model_path=str(missing))))
    path = tmp_path / "tiny.onnx"
    path.write_bytes(_onnx_model(_rows(False)[None], INPUT))
    with pytest.raises(ValueError, match="input_size"):
        YoloxOnnxDetector(YoloxConfig(model_path=str(path), input_size=(64, 64)))
    with pytest.raises(ValueError, match="multiples of 32"):
        YoloxConfig(input_size=(100, 96))
