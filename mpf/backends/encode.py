"""ROS 1 messages as field values, computed once, filled into rospy's or rosbags' classes.

Each encoder returns a ``Fields``: the message's ROS 1 type ("nav_msgs/Odometry") and
its values, every field given (rosbags' classes want them all). Values are numbers,
strings, ``Fields``, lists of ``Fields``, numeric arrays (float64) or ``bytes`` (uint8[]).
``to_rospy`` builds the rospy message (``rospy.Time`` stamps, arrays as lists) for
publishing, ``to_rosbags`` the rosbags message (``builtin_interfaces/msg/Time`` stamps,
arrays as numpy) for a bag; the two carry the same values. Stamps are float seconds in
mpf, (secs, nsecs) in the message; quaternions (x, y, z, w); no ROS import here.
"""
from __future__ import annotations

import importlib
import math
from dataclasses import dataclass

import cv2
import numpy as np

from mpf.backends.topics import pack_rows
from mpf.camera import CameraIntrinsics
from mpf.types import Pose2D

TIME = "time"
"""The ROS 1 builtin time: values ``secs``, ``nsecs``."""


@dataclass(frozen=True)
class Fields:
    """One message: its ROS 1 type name ("pkg/Name", or TIME) and its field values."""

    type: str
    values: dict


def fields(type_name: str, **values) -> Fields:
    return Fields(type_name, values)


def yaw_quaternion(yaw: float) -> tuple[float, float, float, float]:
    """Rotation about z by ``yaw`` (rad) as (x, y, z, w)."""
    return 0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)


def time_fields(seconds: float) -> tuple[int, int]:
    """Seconds -> (secs, nsecs) of a ROS time, rounded to the nearest nanosecond (so a
    stamp read with ``stamp_seconds`` and written back keeps its ``stamp_key``)."""
    return divmod(int(round(seconds * 1e9)), 1_000_000_000)


def image_to_fields(image: np.ndarray) -> dict:
    """(H, W, 3) uint8 RGB -> the sensor_msgs/Image body (all but header), rgb8."""
    height, width = image.shape[:2]
    return dict(height=height, width=width, encoding="rgb8", is_bigendian=0,
                step=3 * width, data=np.ascontiguousarray(image, np.uint8).tobytes())


def camera_info_fields(k: CameraIntrinsics) -> dict:
    """Intrinsics -> the sensor_msgs/CameraInfo body (all but header), plumb_bob, no distortion."""
    return dict(width=k.width, height=k.height, distortion_model="plumb_bob", D=[0.0] * 5,
                K=[k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0],
                R=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                P=[k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0])


def stamp(t: float) -> Fields:
    secs, nsecs = time_fields(t)
    return fields(TIME, secs=secs, nsecs=nsecs)


def header(t: float, frame_id: str) -> Fields:
    return fields("std_msgs/Header", seq=0, stamp=stamp(t), frame_id=frame_id)


def _quaternion(q) -> Fields:
    return fields("geometry_msgs/Quaternion", x=q[0], y=q[1], z=q[2], w=q[3])


def _vector(x: float = 0.0, y: float = 0.0, z: float = 0.0, type_name: str = "geometry_msgs/Vector3") -> Fields:
    return fields(type_name, x=x, y=y, z=z)


def _pose(p: Pose2D) -> Fields:
    return fields("geometry_msgs/Pose", position=_vector(p.x, p.y, 0.0, "geometry_msgs/Point"),
                  orientation=_quaternion(yaw_quaternion(p.yaw)))


# ---- encoders ---------------------------------------------------------------------

def clock(t: float) -> Fields:
    """rosgraph_msgs/Clock at ``t`` (s)."""
    return fields("rosgraph_msgs/Clock", clock=stamp(t))


def string(text: str) -> Fields:
    return fields("std_msgs/String", data=text)


def boolean(value: bool) -> Fields:
    return fields("std_msgs/Bool", data=bool(value))


def image(rgb: np.ndarray, t: float, frame_id: str) -> Fields:
    """(H, W, 3) uint8 RGB -> sensor_msgs/Image, rgb8."""
    return fields("sensor_msgs/Image", header=header(t, frame_id), **image_to_fields(rgb))


def compressed_image(rgb: np.ndarray, t: float, frame_id: str, quality: int = 90) -> Fields:
    """(H, W, 3) uint8 RGB -> sensor_msgs/CompressedImage, JPEG of ``quality`` (1-100)."""
    ok, data = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
    if not ok:
        raise ValueError("JPEG encoding failed")
    return fields("sensor_msgs/CompressedImage", header=header(t, frame_id), format="jpeg", data=data.tobytes())


def camera_info(k: CameraIntrinsics, t: float, frame_id: str) -> Fields:
    """sensor_msgs/CameraInfo of pinhole intrinsics: plumb_bob with zero distortion."""
    roi = fields("sensor_msgs/RegionOfInterest", x_offset=0, y_offset=0, height=0, width=0, do_rectify=False)
    return fields("sensor_msgs/CameraInfo", header=header(t, frame_id), **camera_info_fields(k),
                  binning_x=0, binning_y=0, roi=roi)


def odometry(t: float, frame_id: str, child_frame_id: str, pose: Pose2D, v: float, w: float) -> Fields:
    """nav_msgs/Odometry of a planar pose (m, rad) and body rates (m/s, rad/s); zero covariances."""
    cov = np.zeros(36)
    twist = fields("geometry_msgs/Twist", linear=_vector(x=v), angular=_vector(z=w))
    return fields("nav_msgs/Odometry", header=header(t, frame_id), child_frame_id=child_frame_id,
                  pose=fields("geometry_msgs/PoseWithCovariance", pose=_pose(pose), covariance=cov),
                  twist=fields("geometry_msgs/TwistWithCovariance", twist=twist, covariance=cov))


def tf_message(t: float, transforms: list[tuple[str, str, np.ndarray, tuple]]) -> Fields:
    """tf2_msgs/TFMessage of (parent, child, (3,) translation m, (x, y, z, w)) transforms."""
    return fields("tf2_msgs/TFMessage", transforms=[
        fields("geometry_msgs/TransformStamped", header=header(t, parent), child_frame_id=child,
               transform=fields("geometry_msgs/Transform", translation=_vector(*map(float, translation)),
                                rotation=_quaternion(q)))
        for parent, child, translation, q in transforms])


def pose_array(t: float, frame_id: str, poses: list[Pose2D]) -> Fields:
    """geometry_msgs/PoseArray of planar poses (z = 0)."""
    return fields("geometry_msgs/PoseArray", header=header(t, frame_id), poses=[_pose(p) for p in poses])


def rows_cloud(rows: np.ndarray, names: tuple[str, ...], t: float, frame_id: str) -> Fields:
    """sensor_msgs/PointCloud2 of (N, F) float32 rows (mpf.backends.topics layout)."""
    body = pack_rows(rows, names)
    cloud_fields = [fields("sensor_msgs/PointField", name=n, offset=o, datatype=d, count=c)
                    for n, o, d, c in body.pop("fields")]
    return fields("sensor_msgs/PointCloud2", header=header(t, frame_id), fields=cloud_fields, **body)


# ---- filling ----------------------------------------------------------------------

def to_rospy(msg: Fields):
    """The rospy message of ``msg`` (needs rospy and the message packages)."""
    if msg.type == TIME:
        import rospy

        return rospy.Time(msg.values["secs"], msg.values["nsecs"])
    package, name = msg.type.split("/")
    cls = getattr(importlib.import_module(f"{package}.msg"), name)
    return cls(**{key: _rospy_value(value) for key, value in msg.values.items()})


def _rospy_value(value):
    if isinstance(value, Fields):
        return to_rospy(value)
    if isinstance(value, list):
        return [_rospy_value(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


def to_rosbags(msg: Fields, typestore):
    """The rosbags message of ``msg`` from ``typestore`` (ROS 1: rosbags' Noetic store)."""
    if msg.type == TIME:
        return typestore.types["builtin_interfaces/msg/Time"](sec=msg.values["secs"], nanosec=msg.values["nsecs"])
    package, name = msg.type.split("/")
    cls = typestore.types[f"{package}/msg/{name}"]
    return cls(**{key: _rosbags_value(value, typestore) for key, value in msg.values.items()})


def _rosbags_value(value, typestore):
    if isinstance(value, Fields):
        return to_rosbags(value, typestore)
    if isinstance(value, bytes):
        return np.frombuffer(value, np.uint8)
    if isinstance(value, list) and value and not isinstance(value[0], Fields):
        return np.asarray(value, float)  # numeric arrays (float64[]); lists of messages stay lists
    if isinstance(value, list):
        return [_rosbags_value(v, typestore) for v in value]
    return value
