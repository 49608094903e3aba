"""ROS 1 messages <-> mpf types, with validation; no ROS import needed.

Every reader takes a message object of any library (rospy's generated classes, rosbags'
dataclasses or a test double with the same attribute names) and raises ``BadInput``
when the message cannot be trusted: wrong encoding or size, non-finite numbers, a zero
focal length. (The quaternion and transform-chain helpers are mpf.backends.bag's.)
"""
from __future__ import annotations

import math

import numpy as np

from mpf.backends import topics
from mpf.backends.bag.messages import quaternion_yaw
from mpf.backends.encode import camera_info_fields, image_to_fields, time_fields  # the node's encoders
from mpf.camera import CameraIntrinsics
from mpf.types import Detection, Odometry, Pose2D

IMAGE_ENCODINGS = {"rgb8": 3, "bgr8": 3, "mono8": 1}
"""sensor_msgs/Image encodings accepted (the node's and the bag reader's alike), with their
channel counts; mono8 becomes grey RGB."""


class BadInput(ValueError):
    """A message rejected as input; ``kind`` names the stream (image, camera_info, ...)."""

    def __init__(self, kind: str, message: str):
        self.kind = kind
        super().__init__(f"{kind}: {message}")


def stamp_seconds(stamp) -> float:
    """A ROS time (secs, nsecs) -> seconds."""
    return int(stamp.secs) + 1e-9 * int(stamp.nsecs)


def stamp_key(stamp) -> int:
    """A ROS time -> integer nanoseconds (exact key for matching messages by stamp)."""
    return int(stamp.secs) * 1_000_000_000 + int(stamp.nsecs)


def image_from_msg(msg) -> np.ndarray:
    """sensor_msgs/Image (rgb8, bgr8 or mono8) -> (H, W, 3) uint8 RGB array (a copy)."""
    channels = IMAGE_ENCODINGS.get(msg.encoding)
    if channels is None:
        raise BadInput("image", f"encoding {msg.encoding!r} is not one of {', '.join(IMAGE_ENCODINGS)}")
    width, height, step = int(msg.width), int(msg.height), int(msg.step)
    if width <= 0 or height <= 0 or step < channels * width:
        raise BadInput("image", f"size {width}x{height} with row step {step} does not hold {msg.encoding}")
    data = np.frombuffer(bytes(msg.data), np.uint8)
    if data.size != step * height:
        raise BadInput("image", f"holds {data.size} bytes, expected {step} x {height}")
    image = data.reshape(height, step)[:, :channels * width].reshape(height, width, channels)
    if msg.encoding == "mono8":
        return np.repeat(image, 3, axis=2)
    return np.ascontiguousarray(image[:, :, ::-1] if msg.encoding == "bgr8" else image)


def image_from_compressed(msg) -> np.ndarray:
    """sensor_msgs/CompressedImage (jpeg or png) -> (H, W, 3) uint8 RGB array."""
    import cv2

    bgr = cv2.imdecode(np.frombuffer(bytes(msg.data), np.uint8), cv2.IMREAD_COLOR)
    if bgr is None:
        raise BadInput("image", f"compressed data ({msg.format!r}, {len(msg.data)} bytes) does not decode")
    return np.ascontiguousarray(bgr[:, :, ::-1])


def intrinsics_from_camera_info(msg) -> CameraIntrinsics:
    """sensor_msgs/CameraInfo -> pinhole intrinsics from K (distortion is not modelled)."""
    k = [float(v) for v in msg.K]
    width, height = int(msg.width), int(msg.height)
    if len(k) != 9 or not all(math.isfinite(v) for v in k):
        raise BadInput("camera_info", f"K {k} is not 9 finite numbers")
    fx, fy, cx, cy = k[0], k[4], k[2], k[5]
    if width <= 0 or height <= 0:
        raise BadInput("camera_info", f"image size {width}x{height} is not positive")
    if fx <= 0 or fy <= 0:
        raise BadInput("camera_info", f"focal length fx {fx}, fy {fy} is not positive")
    return CameraIntrinsics(width, height, fx, fy, cx, cy)


def odometry_from_msg(msg) -> Odometry:
    """nav_msgs/Odometry -> planar Odometry (header stamp, x, y, yaw, body v and w)."""
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    values = (p.x, p.y, q.x, q.y, q.z, q.w, msg.twist.twist.linear.x, msg.twist.twist.angular.z)
    if not all(math.isfinite(float(v)) for v in values):
        raise BadInput("odometry", "pose or twist is not finite")
    if abs(math.sqrt(q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2) - 1.0) > 0.1:
        raise BadInput("odometry", "orientation is not a unit quaternion")
    return Odometry(stamp_seconds(msg.header.stamp), Pose2D(float(p.x), float(p.y), quaternion_yaw(q)),
                    float(msg.twist.twist.linear.x), float(msg.twist.twist.angular.z))


def detections_from_cloud(msg) -> list[Detection]:
    """PointCloud2 rows in topics.DETECTION_FIELDS -> detections (non-finite rows are
    left for the pipeline's own sanitising)."""
    try:
        rows = topics.unpack_rows(msg, topics.DETECTION_FIELDS)
    except ValueError as exc:
        raise BadInput("detections", str(exc)) from None
    return topics.rows_to_detections(rows)
