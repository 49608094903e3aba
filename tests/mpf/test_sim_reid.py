"""The sim_reid descriptor (onnxruntime), its training parts and its retrieval metrics."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from mpf.configio import ConfigError
from mpf.perception.features import FeatureConfig, make_feature_extractor
from mpf.perception.onnx_descriptor import SHIPPED_MODEL, OnnxDescriptor, SimReidConfig
from mpf.perception.training.metrics import retrieval_metrics

BOXES = np.array([[20, 40, 120, 320], [180, 40, 280, 320], [340, 0, 440, 360], [500, 100, 660, 380.0]])


@pytest.fixture(scope="module")
def shipped():
    return make_feature_extractor(FeatureConfig(kind="sim_reid"))


@pytest.fixture(scope="module")
def image() -> np.ndarray:
    return np.random.default_rng(1).integers(0, 256, (360, 640, 3), dtype=np.uint8)


def test_shipped_model_gives_unit_rows_deterministically(shipped, image):
    assert isinstance(shipped, OnnxDescriptor) and shipped.crop_size == (64, 128)
    rows = shipped.extract(image, BOXES)
    assert rows.shape == (4, shipped.dim) and rows.dtype == np.float32
    np.testing.assert_allclose(np.linalg.norm(rows, axis=1), 1.0, atol=1e-5)
    np.testing.assert_array_equal(rows, shipped.extract(image, BOXES))
    one_by_one = np.vstack([shipped.extract(image, b[None]) for b in BOXES])
    np.testing.assert_allclose(rows, one_by_one, atol=1e-5)
    assert shipped.extract(image, BOXES[:0]).shape == (0, shipped.dim)
    assert SHIPPED_MODEL.stat().st_size <= 10e6


def test_missing_or_corrupt_model_is_a_one_line_error(tmp_path):
    with pytest.raises(ConfigError, match="none.onnx: sim_reid ONNX model not found"):
        OnnxDescriptor(SimReidConfig(model_path=str(tmp_path / "none.onnx")))
    bad = tmp_path / "bad.onnx"
    bad.write_bytes(b"\x08\x07 this is not a protobuf of a graph")
    with pytest.raises(ConfigError, match="bad.onnx: not a loadable ONNX model") as err:
        OnnxDescriptor(SimReidConfig(model_path=str(bad)))
    assert "\n" not in str(err.value)


def test_descriptor_runs_without_torch(image):
    code = ("import sys, numpy as np; from mpf.perception.features import FeatureConfig, make_feature_extractor; "
            "e = make_feature_extractor(FeatureConfig(kind='sim_reid')); "
            "e.extract(np.zeros((360, 640, 3), np.uint8), np.array([[0, 0, 50, 100.0]])); "
            "assert 'torch' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_retrieval_metrics():
    labels = np.repeat(np.arange(4), 3)
    perfect = np.eye(4)[labels]
    assert retrieval_metrics(perfect, labels) == (1.0, 1.0)
    swapped = perfect.copy()
    swapped[0] = perfect[3]  # a crop of identity 0 looks like identity 1
    rank1, mean_ap = retrieval_metrics(swapped, labels)
    assert rank1 < 1.0 and mean_ap < 1.0


def test_triplet_loss_and_resumed_training_match(tmp_path):
    torch = pytest.importorskip("torch")
    from mpf.perception.training.data import Crops
    from mpf.perception.training.losses import batch_hard_triplet
    from mpf.perception.training.trainer import TrainConfig, train

    f = torch.tensor([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 1.0]])
    y = torch.tensor([0, 0, 1, 1])
    assert float(batch_hard_triplet(f, y, 0.3)) == 0.0
    assert float(batch_hard_triplet(f, torch.tensor([0, 1, 0, 1]), 0.3)) == pytest.approx(0.3 + 2 ** 0.5)

    rng = np.random.default_rng(0)
    data = Crops(rng.integers(0, 256, (24, 128, 64, 3), dtype=np.uint8), np.repeat(np.arange(6), 4),
                 np.array([0, 0, 2, 3, 3, 5]))
    cfg = TrainConfig(steps=4, p=3, k=2, checkpoint_every=2, warmup=2)
    whole = train(data, tmp_path / "whole", cfg, progress=False).net
    assert train(data, tmp_path / "cut", cfg, progress=False, stop_after=3).steps == 3
    resumed = train(data, tmp_path / "cut", cfg, progress=False)
    assert resumed.steps == 4
    for (name, a), b in zip(whole.state_dict().items(), resumed.net.state_dict().values()):
        assert torch.equal(a, b), name
    with pytest.raises(ConfigError, match="checkpoint of another run"):
        train(data, tmp_path / "cut", TrainConfig(steps=5, p=3, k=2), progress=False)
