"""`mpf record --format ros1|ros2|mcap`: each format reads back the same frames,
detections and ground truth, carries Foxglove image annotations of the boxes, and
`mpf evaluate` scores a ROS 2 bag as it scores the ROS 1 one."""
import json

import numpy as np
import pytest

from mpf.backends import topics as T
from mpf.backends.bag import BagFile, BagFrames
from mpf.backends.bag.foxglove import IMAGE_ANNOTATIONS
from mpf.cli import main

SECONDS = 2.0
NAMES = {"ros1": "episode.bag", "ros2": "episode_ros2", "mcap": "episode_mcap"}


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    """The same 2 s oracle episode of the default scenario in each format."""
    folder = tmp_path_factory.mktemp("formats")
    for fmt, name in NAMES.items():
        assert main(["record", "default", "--out", str(folder / name), "--seconds", str(SECONDS),
                     "--format", fmt, "--quiet"]) == 0
    return {fmt: folder / name for fmt, name in NAMES.items()}


def read(path):
    with BagFile(path) as bag:
        frames = list(BagFrames(bag))
        return frames, bag.damage(), bag.topics


@pytest.mark.parametrize("fmt", ["ros2", "mcap"])
def test_a_ros2_bag_reads_back_what_the_ros1_bag_holds(bags, fmt):
    reference, _, _ = read(bags["ros1"])
    frames, damage, topics = read(bags[fmt])
    assert damage == {"skipped_messages": {}, "unreadable_messages": 0}
    assert len(frames) == len(reference) >= 25
    for got, want in zip(frames, reference):
        assert got.frame.stamp == want.frame.stamp and got.frame.seq == want.frame.seq
        np.testing.assert_array_equal(got.frame.image, want.frame.image)  # the same JPEG bytes
        assert got.frame.camera == want.frame.camera and got.frame.odom == want.frame.odom
        assert len(got.detections) == len(want.detections)
        for a, b in zip(got.detections, want.detections):
            np.testing.assert_array_equal(a.box, b.box)
            assert a.score == b.score
        assert (got.truth.names, got.truth.target) == (want.truth.names, want.truth.target)
        np.testing.assert_array_equal(got.truth.boxes, want.truth.boxes)
        np.testing.assert_array_equal(got.truth.visible_fraction, want.truth.visible_fraction)
        assert got.truth.people == want.truth.people and got.truth.robot == want.truth.robot
    if fmt == "mcap":
        assert (bags[fmt] / f"{bags[fmt].name}.mcap").is_file()  # the file Foxglove opens


@pytest.mark.parametrize("fmt", ["ros1", "ros2", "mcap"])
def test_boxes_are_also_foxglove_image_annotations(bags, fmt):
    frames, _, topics = read(bags[fmt])
    for topic in (T.DETECTION_ANNOTATIONS, T.GT_BOX_ANNOTATIONS):
        assert topics[topic].msgtype == IMAGE_ANNOTATIONS and topics[topic].count == len(frames)
    with BagFile(bags[fmt]) as bag:
        _, _, first = next(bag.messages([T.GT_BOX_ANNOTATIONS]))
    truth = frames[0].truth
    in_view = [i for i in range(len(truth.names)) if truth.box(i) is not None]
    assert [t.text for t in first.texts] == [truth.names[i] + (" (target)" if i == truth.target else "")
                                             for i in in_view]
    u0, v0, u1, v1 = truth.box(in_view[0])
    corners = [(p.x, p.y) for p in first.points[0].points]
    np.testing.assert_allclose(corners, [(u0, v0), (u1, v0), (u1, v1), (u0, v1)], atol=1e-4)  # float32 rows
    assert (first.points[0].timestamp.sec, first.points[0].timestamp.nanosec) == divmod(
        round(frames[0].frame.stamp * 1e9), 10 ** 9)


def test_evaluate_scores_an_mcap_bag_as_the_ros1_bag(bags, tmp_path):
    metrics = {}
    for fmt in ("ros1", "mcap"):
        out = tmp_path / fmt
        assert main(["evaluate", str(bags[fmt]), "--pipeline", "WIDTH_GRR", "--out", str(out), "--quiet"]) == 0
        metrics[fmt] = json.loads((out / "metrics.json").read_text())["variants"]["WIDTH_GRR"]
    for key in ("frames", "frames_with_truth", "precision_curve", "distance_error_m"):
        assert metrics["mcap"][key] == metrics["ros1"][key]


def test_a_bad_format_and_a_folder_that_is_no_bag_are_refused_in_one_line(tmp_path, capsys):
    assert main(["record", "default", "--out", str(tmp_path / "x"), "--format", "ros3", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--format" in err and "'ros3'" in err
    (tmp_path / "photos").mkdir()
    assert main(["record", "default", "--out", str(tmp_path / "photos"), "--format", "ros2", "--overwrite",
                 "--quiet"]) == 2
    assert "not a ROS 2 bag" in capsys.readouterr().err
    assert main(["evaluate", str(tmp_path / "photos"), "--pipeline", "WIDTH_GRR", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "not a readable ROS 2 bag" in err
