"""ROS 1 messages of bags through rosbags' Noetic typestore (no ROS installation needed).

Encoders build the messages ``mpf record`` writes (mpf.backends.encode's field values,
filled into rosbags' classes); decoders turn the messages a bag
holds into mpf types. Message type names are rosbags' ("sensor_msgs/msg/Image"); stamps
are float seconds in mpf and integer nanoseconds in the bag (``to_ns``). Quaternions are
(x, y, z, w) as in geometry_msgs.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from mpf.backends import encode as E
from mpf.camera import CameraIntrinsics
from mpf.types import Odometry, Pose2D

COMPRESSED_IMAGE = "sensor_msgs/msg/CompressedImage"
IMAGE = "sensor_msgs/msg/Image"
CAMERA_INFO = "sensor_msgs/msg/CameraInfo"
ODOMETRY = "nav_msgs/msg/Odometry"
TF = "tf2_msgs/msg/TFMessage"
POSE_ARRAY = "geometry_msgs/msg/PoseArray"
POINT_CLOUD = "sensor_msgs/msg/PointCloud2"
STRING = "std_msgs/msg/String"
IMAGE_TYPES = (COMPRESSED_IMAGE, IMAGE)



@lru_cache(maxsize=1)
def typestore():
    """The ROS 1 Noetic typestore plus tf2_msgs/TFMessage (which rosbags lacks) and the
    foxglove_msgs image annotations."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    from mpf.backends.bag import foxglove

    store = get_typestore(Stores.ROS1_NOETIC)
    store.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", TF))
    foxglove.register(store)
    return store


def to_ns(t: float) -> int:
    """Seconds -> integer nanoseconds (rounded)."""
    return int(round(t * 1e9))


def stamp_ns(header) -> int:
    """A std_msgs/Header's stamp in nanoseconds."""
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def quaternion_yaw(q) -> float:
    """Heading (rad) of a geometry_msgs/Quaternion: the yaw of its z-y-x Euler angles."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def matrix_quaternion(r: np.ndarray) -> tuple[float, float, float, float]:
    """(3, 3) rotation matrix -> unit quaternion (x, y, z, w), w >= 0."""
    r = np.asarray(r, float)
    w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2, r[2, 1] - r[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2, r[0, 2] - r[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2, r[1, 0] - r[0, 1])
    q = np.array([x, y, z, w]) / math.sqrt(x * x + y * y + z * z + w * w)
    return tuple(float(v) for v in q)


def quaternion_matrix(q) -> np.ndarray:
    """geometry_msgs/Quaternion (or (x, y, z, w)) -> (3, 3) rotation matrix."""
    x, y, z, w = (q.x, q.y, q.z, q.w) if hasattr(q, "w") else q
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


# ---- encoders: mpf.backends.encode's, as rosbags messages ---------------------------

def _bag(msg: E.Fields):
    return E.to_rosbags(msg, typestore())


def header(t: float, frame_id: str):
    return _bag(E.header(t, frame_id))


def compressed_image(rgb: np.ndarray, t: float, frame_id: str, quality: int):
    """(H, W, 3) uint8 RGB -> sensor_msgs/CompressedImage, format "jpeg"."""
    return _bag(E.compressed_image(rgb, t, frame_id, quality))


def camera_info(k: CameraIntrinsics, t: float, frame_id: str):
    """sensor_msgs/CameraInfo of pinhole intrinsics: plumb_bob with zero distortion."""
    return _bag(E.camera_info(k, t, frame_id))


def odometry(t: float, frame_id: str, child_frame_id: str, pose: Pose2D, v: float, w: float):
    """nav_msgs/Odometry of a planar pose (m, rad) and body rates (m/s, rad/s); zero covariances."""
    return _bag(E.odometry(t, frame_id, child_frame_id, pose, v, w))


def tf_message(t: float, transforms: list[tuple[str, str, np.ndarray, tuple]]):
    """tf2_msgs/TFMessage of (parent, child, (3,) translation m, (x, y, z, w)) transforms."""
    return _bag(E.tf_message(t, transforms))


def pose_array(t: float, frame_id: str, poses: list[Pose2D]):
    """geometry_msgs/PoseArray of planar poses (z = 0)."""
    return _bag(E.pose_array(t, frame_id, poses))


def rows_cloud(rows: np.ndarray, names: tuple[str, ...], t: float, frame_id: str):
    """sensor_msgs/PointCloud2 of (N, F) float32 rows (mpf.backends.topics layout)."""
    return _bag(E.rows_cloud(rows, names, t, frame_id))


def string(text: str):
    return _bag(E.string(text))


# ---- decoders ---------------------------------------------------------------------

def decode_image(msg, msgtype: str) -> np.ndarray:
    """CompressedImage (jpeg/png) or Image (rgb8/bgr8/mono8) -> (H, W, 3) uint8 RGB, by
    the node's own readers (mpf.backends.ros.convert: one behaviour for live and recorded
    images). Raises ValueError (convert.BadInput) for an unsupported encoding or bad data.
    """
    from mpf.backends.ros import convert

    if msgtype == COMPRESSED_IMAGE:
        return convert.image_from_compressed(msg)
    return convert.image_from_msg(msg)


def intrinsics_from_info(msg) -> CameraIntrinsics:
    """sensor_msgs/CameraInfo (ROS 1 field K, ROS 2 k) -> pinhole intrinsics (distortion
    ignored). Raises ValueError when K holds no focal length or the size is zero.
    """
    k = np.asarray(msg.K if hasattr(msg, "K") else msg.k, float)
    if k.shape != (9,) or not (k[0] > 0 and k[4] > 0) or msg.width == 0 or msg.height == 0:
        raise ValueError("camera_info has no intrinsics (K or size is zero)")
    return CameraIntrinsics(int(msg.width), int(msg.height), float(k[0]), float(k[4]),
                            float(k[2]), float(k[5]))


def odometry_from_msg(msg) -> Odometry:
    """nav_msgs/Odometry -> planar Odometry (stamp s, pose, forward and yaw rates)."""
    p = msg.pose.pose
    return Odometry(stamp_ns(msg.header) * 1e-9,
                    Pose2D(float(p.position.x), float(p.position.y), quaternion_yaw(p.orientation)),
                    float(msg.twist.twist.linear.x), float(msg.twist.twist.angular.z))


def poses_from_array(msg) -> list[Pose2D]:
    """geometry_msgs/PoseArray -> planar poses."""
    return [Pose2D(float(p.position.x), float(p.position.y), quaternion_yaw(p.orientation))
            for p in msg.poses]
