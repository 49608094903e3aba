"""Message validation and conversion of the ROS backend (no ROS needed: messages are
test doubles with the rospy attribute names)."""
import math
from types import SimpleNamespace as NS

import cv2
import numpy as np
import pytest

from mpf.backends import topics
from mpf.backends.ros import convert
from mpf.camera import D435I_COLOR_640x360
from mpf.types import Detection


def stamp(t: float):
    secs, nsecs = convert.time_fields(t)
    return NS(secs=secs, nsecs=nsecs)


def image_msg(rgb: np.ndarray, encoding="rgb8", pad=0, t=1.0):
    h, w = rgb.shape[:2]
    pixels = rgb[:, :, ::-1] if encoding == "bgr8" else rgb
    rows = np.zeros((h, 3 * w + pad), np.uint8)
    rows[:, :3 * w] = pixels.reshape(h, -1)
    return NS(header=NS(stamp=stamp(t)), encoding=encoding, width=w, height=h, step=3 * w + pad,
              data=rows.tobytes())


def info_msg(k=D435I_COLOR_640x360, **changes):
    msg = NS(**convert.camera_info_fields(k))
    for key, value in changes.items():
        setattr(msg, key, value)
    return msg


def odom_msg(x=1.0, y=2.0, yaw=0.5, v=0.3, w=-0.1, t=1.0, q=None):
    q = q or (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))
    pose = NS(position=NS(x=x, y=y, z=0.0), orientation=NS(x=q[0], y=q[1], z=q[2], w=q[3]))
    twist = NS(linear=NS(x=v, y=0.0, z=0.0), angular=NS(x=0.0, y=0.0, z=w))
    return NS(header=NS(stamp=stamp(t)), pose=NS(pose=pose), twist=NS(twist=twist))


def cloud_msg(rows, names=topics.DETECTION_FIELDS, t=1.0):
    body = topics.pack_rows(rows, names)
    body["fields"] = [NS(name=n, offset=o, datatype=d, count=c) for n, o, d, c in body["fields"]]
    return NS(header=NS(stamp=stamp(t)), **body)


RGB = np.random.default_rng(0).integers(0, 256, size=(36, 64, 3), dtype=np.uint8)


@pytest.mark.parametrize("encoding", ["rgb8", "bgr8"])
@pytest.mark.parametrize("pad", [0, 8])
def test_raw_images_decode_to_rgb_whatever_the_encoding_and_row_padding(encoding, pad):
    assert np.array_equal(convert.image_from_msg(image_msg(RGB, encoding, pad)), RGB)


def test_image_fields_round_trip():
    msg = NS(**convert.image_to_fields(RGB))
    assert np.array_equal(convert.image_from_msg(msg), RGB)


def test_mono8_decodes_to_grey_rgb_in_the_node_and_the_bag_reader_alike():
    from mpf.backends.bag.messages import IMAGE, decode_image

    grey = RGB[:, :, :1]
    msg = NS(header=NS(stamp=stamp(1.0)), encoding="mono8", width=RGB.shape[1], height=RGB.shape[0],
             step=RGB.shape[1], data=grey.tobytes())
    expected = np.repeat(grey, 3, axis=2)
    assert np.array_equal(convert.image_from_msg(msg), expected)
    assert np.array_equal(decode_image(msg, IMAGE), expected)


@pytest.mark.parametrize("change, problem", [
    (dict(encoding="bayer_rggb8"), "encoding"),
    (dict(encoding="16UC1"), "encoding"),
    (dict(width=0), "size"),
    (dict(step=10), "size"),
    (dict(data=b"\0" * 100), "bytes"),
])
def test_bad_raw_images_are_rejected(change, problem):
    msg = image_msg(RGB)
    for key, value in change.items():
        setattr(msg, key, value)
    with pytest.raises(convert.BadInput, match=problem) as err:
        convert.image_from_msg(msg)
    assert err.value.kind == "image"


def test_compressed_images_decode_and_garbage_is_rejected():
    ok, png = cv2.imencode(".png", RGB[:, :, ::-1])
    assert np.array_equal(convert.image_from_compressed(NS(format="png", data=png.tobytes())), RGB)
    with pytest.raises(convert.BadInput, match="does not decode"):
        convert.image_from_compressed(NS(format="jpeg", data=b"not an image"))


def test_camera_info_gives_its_intrinsics():
    assert convert.intrinsics_from_camera_info(info_msg()) == D435I_COLOR_640x360


@pytest.mark.parametrize("change", [
    dict(K=[0.0] * 9),
    dict(K=[459.3, 0, 315.7, 0, 0.0, 178.3, 0, 0, 1]),
    dict(K=[math.nan, 0, 315.7, 0, 458.0, 178.3, 0, 0, 1]),
    dict(K=[459.3, 0, 315.7]),
    dict(width=0),
])
def test_camera_info_without_usable_intrinsics_is_rejected(change):
    with pytest.raises(convert.BadInput) as err:
        convert.intrinsics_from_camera_info(info_msg(**change))
    assert err.value.kind == "camera_info"


def test_odometry_becomes_a_planar_pose_with_body_rates():
    odom = convert.odometry_from_msg(odom_msg(t=12.25))
    assert odom.stamp == pytest.approx(12.25)
    assert (odom.pose.x, odom.pose.y, odom.pose.yaw) == pytest.approx((1.0, 2.0, 0.5))
    assert (odom.v, odom.w) == pytest.approx((0.3, -0.1))


@pytest.mark.parametrize("msg", [odom_msg(x=math.nan), odom_msg(v=math.inf),
                                 odom_msg(q=(0.0, 0.0, math.nan, 1.0)), odom_msg(q=(0.0, 0.0, 0.0, 0.0))])
def test_non_finite_or_broken_odometry_is_rejected(msg):
    with pytest.raises(convert.BadInput) as err:
        convert.odometry_from_msg(msg)
    assert err.value.kind == "odometry"


def test_detection_clouds_round_trip_and_bad_layouts_are_rejected():
    dets = [Detection(np.array([10.0, 20.0, 50.0, 200.0]), 0.9, np.array([[30, 40, 1], [25, 190, 1], [35, 195, 0.0]])),
            Detection(np.array([100.0, 30.0, 140.0, 210.0]), 0.8)]
    out = convert.detections_from_cloud(cloud_msg(topics.detections_to_rows(dets)))
    assert [d.score for d in out] == pytest.approx([0.9, 0.8])
    assert np.allclose(out[0].keypoints, dets[0].keypoints) and out[1].keypoints is None
    with pytest.raises(convert.BadInput, match="lacks fields"):
        convert.detections_from_cloud(cloud_msg(np.zeros((1, 6)), topics.GT_BOX_FIELDS))


def test_stamps_survive_a_round_trip_through_seconds():
    for t in (0.0, 1.0 / 15, 21.533333333, 1.7e9 + 0.123456789):
        s = stamp(t)
        again = stamp(convert.stamp_seconds(s))
        assert convert.stamp_key(again) == convert.stamp_key(s)
