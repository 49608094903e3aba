"""Bag reading without the simulator: synthetic bags written with mpf's own encoders."""
import math

import cv2
import numpy as np
import pytest

from mpf.backends import topics as T
from mpf.backends.bag import BagFile, BagFrames, BagWriter
from mpf.backends.bag import messages as M
from mpf.camera import OPTICAL_FROM_LINK, CameraIntrinsics, CameraMount
from mpf.configio import ConfigError
from mpf.types import Detection, Pose2D

K = CameraIntrinsics(64, 36, 46.0, 45.8, 31.6, 17.8)
FPS = 10


def image(i: int) -> np.ndarray:
    """A smooth 64x36 RGB test image that differs per frame."""
    u, v = np.meshgrid(np.arange(64), np.arange(36))
    return np.stack([3 * u + 2 * i, 7 * v, np.full_like(u, 40 + i)], 2).astype(np.uint8)


def write_bag(path, frames=6, bad_jpeg=(), bad_cloud=(), raw=None, odometry=True, info=True):
    """Frames at 10 Hz (stamps 1.0, 1.1, ...), odometry at 50 Hz moving 1 m/s along x,
    a 0.3 rad pitched camera in /tf_static, one detection per frame."""
    mount = CameraMount(x=0.1, z=0.9, pitch=0.3)
    with BagWriter(path) as bag:
        bag.write("/tf_static", M.tf_message(0.0, [
            (T.BASE_FRAME, T.CAMERA_FRAME, mount.translation(), M.matrix_quaternion(mount.rotation())),
            (T.CAMERA_FRAME, T.OPTICAL_FRAME, np.zeros(3), M.matrix_quaternion(OPTICAL_FROM_LINK.T))]), 0.0)
        if odometry:
            for j in range(50, 50 + 5 * frames + 1):
                t = j / 50
                bag.write(T.ODOMETRY, M.odometry(t, T.ODOM_FRAME, T.BASE_FRAME, Pose2D(t - 1.0, 0.0, 0.1 * t),
                                                 1.0, 0.1), t)
        for i in range(frames):
            t = 1.0 + i / FPS
            if raw is None:
                msg = M.compressed_image(image(i), t, T.OPTICAL_FRAME, 95)
                if i in bad_jpeg:
                    msg.data = msg.data[:40]
                bag.write(T.COMPRESSED_IMAGE, msg, t)
            else:
                bag.write(T.IMAGE, raw(image(i), t), t)
            if info:
                bag.write(T.CAMERA_INFO, M.camera_info(K, t, T.OPTICAL_FRAME), t)
            rows = T.detections_to_rows([Detection(np.array([10.0 + i, 5.0, 30.0, 35.0]), 0.9)])
            cloud = M.rows_cloud(rows, T.DETECTION_FIELDS, t, T.OPTICAL_FRAME)
            if i in bad_cloud:
                cloud.data = cloud.data[:-4]
            bag.write(T.DETECTIONS, cloud, t)
    return mount


def read_all(path, **kw):
    with BagFile(path) as bag:
        frames = BagFrames(bag, **kw)
        return list(frames), bag.damage(), frames


def test_frames_read_back_with_intrinsics_mount_interpolated_odometry_and_detections(tmp_path):
    mount = write_bag(tmp_path / "a.bag")
    frames, damage, reader = read_all(tmp_path / "a.bag")
    assert damage == {"skipped_messages": {}, "unreadable_messages": 0} and reader.warnings == []
    assert [f.frame.seq for f in frames] == list(range(6))
    np.testing.assert_allclose([f.frame.stamp for f in frames], 1.0 + np.arange(6) / FPS)
    for i, f in enumerate(frames):
        error = np.abs(f.frame.image.astype(int) - image(i))
        assert error.mean() < 2.0 and error.max() <= 16  # JPEG q95
        assert f.frame.camera.intrinsics == K
        assert f.detections[0].box[0] == pytest.approx(10.0 + i) and f.truth is None
        # odometry is sampled every 20 ms; 1.0 + i/10 falls on a sample, so it is exact
        assert f.frame.odom.pose.x == pytest.approx(f.frame.stamp - 1.0, abs=1e-9)
        assert f.frame.odom.pose.yaw == pytest.approx(0.1 * f.frame.stamp, abs=1e-9)
    got = frames[0].frame.camera.mount
    for name in ("x", "y", "z", "roll", "pitch", "yaw"):
        assert getattr(got, name) == pytest.approx(getattr(mount, name), abs=1e-9)


def test_odometry_is_interpolated_between_samples_and_held_outside():
    stamps = [0, 1_000_000_000]
    odoms = [M.odometry_from_msg(M.odometry(t, "odom", "base_link", Pose2D(t, 2 * t, yaw), 1.0, 0.0))
             for t, yaw in ((0.0, math.pi - 0.1), (1.0, -math.pi + 0.1))]
    from mpf.backends.bag.frames import interpolate_odometry
    mid = interpolate_odometry(stamps, odoms, 250_000_000)
    assert (mid.pose.x, mid.pose.y) == pytest.approx((0.25, 0.5))
    assert abs(math.remainder(mid.pose.yaw - (math.pi - 0.05), 2 * math.pi)) < 1e-9  # short way round
    assert interpolate_odometry(stamps, odoms, 3_000_000_000).pose.x == pytest.approx(1.0)


@pytest.mark.parametrize("encoding", ["rgb8", "bgr8", "mono8"])
def test_raw_images_of_each_encoding_decode_to_rgb(tmp_path, encoding):
    typ = M.typestore().types[M.IMAGE]

    def raw(rgb, t):
        pixels = {"rgb8": rgb, "bgr8": rgb[:, :, ::-1], "mono8": rgb[:, :, :1]}[encoding]
        return typ(header=M.header(t, T.OPTICAL_FRAME), height=36, width=64, encoding=encoding, is_bigendian=0,
                   step=64 * pixels.shape[2], data=np.ascontiguousarray(pixels).ravel())

    write_bag(tmp_path / "raw.bag", frames=2, raw=raw)
    frames, _, _ = read_all(tmp_path / "raw.bag")
    expected = image(1) if encoding != "mono8" else np.repeat(image(1)[:, :, :1], 3, 2)
    np.testing.assert_array_equal(frames[1].frame.image, expected)


def test_missing_topic_error_lists_the_bags_topics(tmp_path):
    write_bag(tmp_path / "a.bag", frames=1)
    with BagFile(tmp_path / "a.bag") as bag, pytest.raises(ConfigError) as err:
        bag.require({T.GT_BOXES: (M.POINT_CLOUD,)}, "evaluation")
    text = str(err.value)
    assert "\n" not in text and f"{T.GT_BOXES} (sensor_msgs/PointCloud2)" in text
    assert f"{T.COMPRESSED_IMAGE}:sensor_msgs/CompressedImage" in text and f"{T.ODOMETRY}:nav_msgs/Odometry" in text


def test_several_image_topics_need_a_choice(tmp_path):
    with BagWriter(tmp_path / "two.bag") as bag:
        for topic in ("/left/image/compressed", "/right/image/compressed"):
            bag.write(topic, M.compressed_image(image(0), 1.0, T.OPTICAL_FRAME, 90), 1.0)
    with BagFile(tmp_path / "two.bag") as bag:
        with pytest.raises(ConfigError, match="several image topics .*/left/image/compressed, /right"):
            BagFrames(bag)
        frames = BagFrames(bag, "/right/image/compressed")
        assert len(list(frames)) == 1
        assert any("camera_info" in w for w in frames.warnings)  # D435i intrinsics scaled to 64x36


def test_without_camera_info_or_odometry_fallbacks_apply_with_warnings(tmp_path):
    write_bag(tmp_path / "bare.bag", frames=2, odometry=False, info=False)
    with BagFile(tmp_path / "bare.bag") as bag:
        frames = BagFrames(bag, intrinsics=K)
        got = list(frames)
    assert got[0].frame.camera.intrinsics == K and got[1].frame.odom.pose == Pose2D(0.0, 0.0, 0.0)
    assert any("camera_info" in w for w in frames.warnings) and any(T.ODOMETRY in w for w in frames.warnings)


def test_corrupt_image_and_pointcloud_are_skipped_and_counted(tmp_path):
    write_bag(tmp_path / "bad.bag", bad_jpeg=(2,), bad_cloud=(4,))
    frames, damage, _ = read_all(tmp_path / "bad.bag")
    assert [f.frame.seq for f in frames] == [0, 1, 3, 4, 5]
    assert frames[3].detections is None and frames[2].detections is not None
    assert damage["skipped_messages"] == {T.COMPRESSED_IMAGE: 1, T.DETECTIONS: 1}


def test_truncated_bag_is_rejected_with_one_line(tmp_path):
    write_bag(tmp_path / "a.bag")
    data = (tmp_path / "a.bag").read_bytes()
    (tmp_path / "cut.bag").write_bytes(data[: len(data) // 2])
    with pytest.raises(ConfigError) as err:
        BagFile(tmp_path / "cut.bag")
    assert "not a readable ROS 1 bag" in str(err.value) and "\n" not in str(err.value)
    (tmp_path / "junk.bag").write_bytes(b"not a bag at all\n")
    with pytest.raises(ConfigError, match="not a readable ROS 1 bag"):
        BagFile(tmp_path / "junk.bag")


def test_damaged_record_mid_bag_reads_up_to_it_and_counts_the_rest(tmp_path):
    from rosbags.rosbag1 import Reader

    write_bag(tmp_path / "a.bag")
    with Reader(tmp_path / "a.bag") as reader:
        conn = next(c for c in reader.connections if c.topic == T.COMPRESSED_IMAGE)
        entry = reader.indexes[conn.id][3]  # the 4th image's record inside its chunk
        offset = reader.chunks[entry.chunk_pos].datapos + entry.offset
    data = bytearray((tmp_path / "a.bag").read_bytes())
    data[offset:offset + 12] = b"\xff" * 12  # its record header length and first field
    (tmp_path / "a.bag").write_bytes(bytes(data))
    frames, damage, _ = read_all(tmp_path / "a.bag")
    assert [f.frame.seq for f in frames] == [0, 1, 2]
    assert damage["unreadable_messages"] == 3


def test_writer_refuses_an_existing_file_and_leaves_nothing_on_error(tmp_path):
    write_bag(tmp_path / "a.bag", frames=1)
    with pytest.raises(ConfigError, match="exists"):
        BagWriter(tmp_path / "a.bag")
    with pytest.raises(RuntimeError):
        with BagWriter(tmp_path / "b.bag") as bag:
            bag.write(T.GT_TARGET, M.string("alice"), 0.0)
            raise RuntimeError("killed")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.bag"]


def test_optical_frame_quaternion_is_the_rep103_one():
    q = M.matrix_quaternion(OPTICAL_FROM_LINK.T)
    assert np.allclose(q, (-0.5, 0.5, -0.5, 0.5)) or np.allclose(q, (0.5, -0.5, 0.5, -0.5))
    np.testing.assert_allclose(M.quaternion_matrix(q), OPTICAL_FROM_LINK.T, atol=1e-12)
    assert cv2.imdecode(np.asarray(M.compressed_image(image(0), 0.0, "f", 90).data), cv2.IMREAD_COLOR) is not None
