"""`mpf record` -> bag -> reader round trip, and `mpf evaluate` / `mpf replay` on it."""
import json

import numpy as np
import pytest

import sim.record
from mpf.backends.bag import BagFile, BagFrames
from mpf.cli import main

SECONDS = 4.0


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """A 4 s oracle episode of the default scenario as a bag, and what the simulator
    produced for each recorded frame (captured by wrapping the frame writer)."""
    bag = tmp_path_factory.mktemp("rec") / "default.bag"
    produced = []
    real = sim.record.frame_messages

    def spy(writer, world, capture, detections, quality):
        produced.append((capture, detections, world.camera))
        real(writer, world, capture, detections, quality)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sim.record, "frame_messages", spy)
        assert main(["record", "default", "--out", str(bag), "--seconds", str(SECONDS), "--quiet"]) == 0
    return bag, produced


def same_pose(a, b) -> bool:
    """Equal positions; yaw equal to rounding (it travels as a quaternion)."""
    return (a.x, a.y) == (b.x, b.y) and a.yaw == pytest.approx(b.yaw, abs=1e-12)


def test_bag_reads_back_the_frames_poses_boxes_and_detections_the_simulator_produced(recorded):
    bag_path, produced = recorded
    with BagFile(bag_path) as bag:
        frames = list(BagFrames(bag))
        assert bag.damage() == {"skipped_messages": {}, "unreadable_messages": 0}
    assert len(frames) == len(produced) > 50
    for got, (capture, detections, camera) in zip(frames, produced):
        frame, truth = got.frame, got.truth
        assert frame.stamp == pytest.approx(capture.stamp, abs=1e-9)
        assert np.abs(frame.image.astype(int) - capture.image).mean() < 3.0  # JPEG q90
        assert frame.camera.intrinsics == camera.intrinsics
        assert frame.camera.mount.z == pytest.approx(camera.mount.z) and abs(frame.camera.mount.pitch) < 1e-12
        # 50 Hz odometry interpolated at the capture time vs the latest sample before it
        assert abs(frame.odom.pose.x - capture.odom.pose.x) <= 0.02 + 1e-9
        assert same_pose(truth.robot, capture.robot_pose)
        assert all(same_pose(a, p.pose) for a, p in zip(truth.people, capture.people, strict=True))
        for i, person in enumerate(capture.people):
            if person.view.box is None:
                assert truth.box(i) is None
            else:
                np.testing.assert_array_equal(truth.box(i), person.view.box)
                assert truth.visible_fraction[i] == pytest.approx(person.view.visible_fraction, abs=1e-6)
        assert len(got.detections) == len(detections)
        for a, b in zip(got.detections, detections):
            np.testing.assert_allclose(a.box, b.box, atol=1e-4)
    assert frames[0].truth.names == ("alice", "bob", "carol") and frames[0].truth.target == 0


def test_record_refuses_an_existing_bag(recorded, capsys):
    bag_path, _ = recorded
    before = bag_path.stat().st_mtime_ns
    assert main(["record", "default", "--out", str(bag_path), "--seconds", "1", "--quiet"]) == 2
    assert "exists; use --overwrite" in capsys.readouterr().err
    assert bag_path.stat().st_mtime_ns == before


def test_evaluate_two_variants_end_to_end(recorded, tmp_path, capsys):
    bag_path, produced = recorded
    out = tmp_path / "eval"
    assert main(["evaluate", str(bag_path), "--pipeline", "WIDTH_GRR", "WIDTH_CCF", "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "WIDTH_GRR" in printed and "WIDTH_CCF" in printed and "P@50px" in printed
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["detector"] == "recorded" and metrics["frames"] == len(produced)
    width = produced[0][2].intrinsics.width
    assert metrics["image_size"] == [width, produced[0][2].intrinsics.height]
    assert metrics["paper_threshold_px"] == 50 * width / 1280
    for name in ("WIDTH_GRR", "WIDTH_CCF"):
        m = metrics["variants"][name]
        assert len(m["precision_curve"]) == 101 and m["precision_curve"] == sorted(m["precision_curve"])
        assert m["precision_at_50px"] == m["precision_curve"][50] and 0.5 < m["precision_at_50px"] <= 1.0
        assert m["precision_at_paper_50px"] <= m["precision_at_50px"]
        assert m["distance_error_m"] and m["frames_target_in_view"] == len(produced)
        lines = (out / f"{name}.txt").read_text().splitlines()
        assert len(lines) == len(produced) and lines[0].split()[0] == "0"
        assert all(len(line.split()) == 5 for line in lines)
    assert (out / "precision.png").stat().st_size > 5_000


def test_evaluate_needs_ground_truth_and_replay_writes_a_video(recorded, tmp_path, capsys):
    bag_path, produced = recorded
    assert main(["evaluate", str(bag_path), "--pipeline", "NOPE", "--out", str(tmp_path / "x")]) == 2
    assert "unknown variant 'NOPE'" in capsys.readouterr().err
    out = tmp_path / "replay"
    assert main(["replay", str(bag_path), "--pipeline", "WIDTH_CCF", "--out", str(out), "--quiet"]) == 0
    assert (out / "video.mp4").stat().st_size > 10_000
    assert len((out / "WIDTH_CCF.txt").read_text().splitlines()) == len(produced)
