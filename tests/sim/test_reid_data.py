"""Re-ID data sets from rendered people, and `mpf train-descriptor` end to end on a tiny one."""
from __future__ import annotations

import numpy as np
import pytest

from sim.reid_data.dataset import load, render_dataset, save
from sim.reid_data.identities import heldout_identities, training_identities
from sim.reid_data.shots import DISTANCE_RANGE, LIGHT_RANGE


def test_identities_are_seeded_groups_of_lookalikes():
    ids = training_identities(40, seed=3)
    assert [i.label for i in ids] == list(range(40))
    assert ids == training_identities(40, seed=3) and ids != training_identities(40, seed=4)
    looks = [i for i in ids if i.group != i.label]
    assert looks and all(0.5 <= i.similarity <= 0.95 for i in looks)
    assert all(ids[i.group].body == i.body and ids[i.group].similarity == 0.0 for i in looks)
    assert {i.body for i in ids} == {"mesh", "cylinder"}
    held = heldout_identities(3, seed=9)
    assert [i.similarity for i in held] == [0.0, 0.5, 0.8, 0.9] * 3


def test_rendered_views_are_deterministic_and_within_ranges(tmp_path):
    ids = training_identities(3, seed=1)
    data = render_dataset(ids, 3, seed=5, progress=False)
    assert data.crops.shape == (9, 128, 64, 3) and data.crops.dtype == np.uint8
    assert np.bincount(data.labels).tolist() == [3, 3, 3]
    assert np.all((data.meta["distance"] >= DISTANCE_RANGE[0]) & (data.meta["distance"] <= DISTANCE_RANGE[1]))
    assert np.all((data.meta["light"] >= LIGHT_RANGE[0]) & (data.meta["light"] <= LIGHT_RANGE[1]))
    again = render_dataset(ids, 3, seed=5, progress=False)
    np.testing.assert_array_equal(data.crops, again.crops)
    save(data, tmp_path / "d.npz")
    back = load(tmp_path / "d.npz")
    np.testing.assert_array_equal(back.crops, data.crops)
    assert back.identities == data.identities


def test_rendering_in_two_processes_gives_the_same_bytes_and_files_join(tmp_path):
    from mpf.perception.training.data import load_crops

    ids = training_identities(20, seed=2)  # two stages
    serial = render_dataset(ids, 2, seed=7, progress=False)
    parallel = render_dataset(ids, 2, seed=7, progress=False, jobs=2)
    np.testing.assert_array_equal(serial.crops, parallel.crops)
    np.testing.assert_array_equal(serial.labels, parallel.labels)
    save(serial, tmp_path / "a.npz")
    save(render_dataset(training_identities(3, seed=4), 2, seed=4, progress=False), tmp_path / "b.npz")
    joined = load_crops(tmp_path / "a.npz", tmp_path / "b.npz")
    assert joined.classes == 23 and len(joined.crops) == 46
    assert sorted(joined.labels[40:].tolist()) == [20, 20, 21, 21, 22, 22]
    assert set(joined.groups[20:]) <= {20, 21, 22} and joined.groups[20] == 20


def test_train_descriptor_end_to_end(tmp_path):
    pytest.importorskip("torch")
    pytest.importorskip("onnx")
    from mpf.cli import main
    from mpf.perception.features import FeatureConfig, make_feature_extractor
    from mpf.perception.onnx_descriptor import SimReidConfig

    out = tmp_path / "run"
    argv = ["train-descriptor", "--out", str(out), "--identities", "5", "--views", "3", "--steps", "3",
            "--batch-ids", "4", "--batch-views", "2", "--quiet"]
    assert main(argv) == 0
    assert {"checkpoint.pt", "sim_reid.onnx", "sim_reid.md", "train_log.csv"} <= {p.name for p in out.iterdir()}
    assert "ONNX parity" in (out / "sim_reid.md").read_text()
    extractor = make_feature_extractor(FeatureConfig(kind="sim_reid", sim_reid=SimReidConfig(
        model_path=str(out / "sim_reid.onnx"))))
    image = np.random.default_rng(0).integers(0, 256, (360, 640, 3), dtype=np.uint8)
    rows = extractor.extract(image, np.array([[10, 20, 110, 300], [300, 0, 420, 360.0]]))
    assert rows.shape == (2, extractor.dim)
    before = (out / "sim_reid.onnx").read_bytes()
    assert main(argv) == 0  # a rerun finds the data set and the finished checkpoint
    assert (out / "sim_reid.onnx").read_bytes() == before


def test_train_descriptor_builds_the_widths_it_is_given_and_rejects_a_zero_width(tmp_path, capsys):
    pytest.importorskip("torch")
    pytest.importorskip("onnx")
    from mpf.cli import main
    from mpf.perception.onnx_descriptor import OnnxDescriptor, SimReidConfig

    out = tmp_path / "run"
    argv = ["train-descriptor", "--out", str(out), "--identities", "5", "--views", "2", "--steps", "1",
            "--batch-ids", "4", "--batch-views", "2", "--widths", "8", "16", "16", "24", "--quiet"]
    assert main(argv) == 0
    assert "widths 8-16-16-24" in (out / "sim_reid.md").read_text()
    descriptor = OnnxDescriptor(SimReidConfig(model_path=str(out / "sim_reid.onnx")))
    image = np.zeros((360, 640, 3), np.uint8)
    assert descriptor.extract(image, np.array([[10, 20, 110, 300.0]])).shape == (1, descriptor.dim)
    assert main(argv[:-6] + ["--widths", "8", "0", "16", "24", "--quiet"]) == 2
    assert "--widths" in capsys.readouterr().err
