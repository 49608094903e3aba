"""One encoding path (mpf.backends.encode): every encoder's values, filled into a rospy
message (what `mpf sim-ros` publishes) and into a rosbags message (what `mpf record`
writes), give the same fields, and both serialize."""
import dataclasses
import io

import numpy as np
import pytest

from mpf.backends import encode as E
from mpf.backends import topics
from mpf.backends.bag.messages import typestore
from mpf.camera import D435I_COLOR_640x360
from mpf.types import Detection, Pose2D

RGB = np.random.default_rng(0).integers(0, 255, (36, 64, 3), dtype=np.uint8)
T = 12.345678901
ENCODED = {
    "clock": E.clock(T),
    "string": E.string("alice,bob"),
    "boolean": E.boolean(True),
    "image": E.image(RGB, T, "optical"),
    "compressed_image": E.compressed_image(RGB, T, "optical", 90),
    "camera_info": E.camera_info(D435I_COLOR_640x360, T, "optical"),
    "odometry": E.odometry(T, "odom", "base_link", Pose2D(1.5, -2.0, 0.7), 0.4, -0.3),
    "tf_message": E.tf_message(T, [("base_link", "camera_link", np.array([0.1, 0.0, 0.5]), (0.0, 0.1, 0.0, 0.995)),
                                   ("odom", "base_link", np.zeros(3), E.yaw_quaternion(1.0))]),
    "pose_array": E.pose_array(T, "world", [Pose2D(1.0, 2.0, 0.5), Pose2D(-1.0, 0.0, -3.0)]),
    "rows_cloud": E.rows_cloud(topics.detections_to_rows([Detection(np.array([1.0, 2.0, 30.0, 80.0]), 0.9)]),
                               topics.DETECTION_FIELDS, T, "optical"),
}


def same(bag_value, ros_value, where: str) -> None:
    """Field by field: rosbags' value (dataclass, numpy array) equals rospy's."""
    if dataclasses.is_dataclass(bag_value):
        if bag_value.__msgtype__ == "builtin_interfaces/msg/Time":
            assert (bag_value.sec, bag_value.nanosec) == (ros_value.secs, ros_value.nsecs), where
            return
        names = [f.name for f in dataclasses.fields(bag_value)  # constants have defaults
                 if f.name != "__msgtype__" and f.default is dataclasses.MISSING]
        assert sorted(names) == sorted(ros_value.__slots__), where
        for name in names:
            same(getattr(bag_value, name), getattr(ros_value, name), f"{where}.{name}")
    elif isinstance(bag_value, list):
        assert len(bag_value) == len(ros_value), where
        for i, (a, b) in enumerate(zip(bag_value, ros_value)):
            same(a, b, f"{where}[{i}]")
    elif isinstance(bag_value, np.ndarray):
        ros_array = np.frombuffer(ros_value, np.uint8) if isinstance(ros_value, bytes) else np.asarray(ros_value)
        np.testing.assert_array_equal(bag_value, ros_array, err_msg=where)
        assert bag_value.dtype.kind == ros_array.dtype.kind or isinstance(ros_value, bytes), where
    else:
        assert bag_value == ros_value and type(bag_value) is type(ros_value), where


@pytest.mark.parametrize("name", list(ENCODED))
def test_rospy_and_rosbags_messages_carry_the_same_fields(name):
    pytest.importorskip("rospy", reason="ROS 1 is not installed (Debian: ros-core python3-rospy)")
    msg = ENCODED[name]
    bag_msg, ros_msg = E.to_rosbags(msg, typestore()), E.to_rospy(msg)
    same(bag_msg, ros_msg, name)
    typestore().serialize_ros1(bag_msg, bag_msg.__msgtype__)
    ros_msg.serialize(io.BytesIO())
