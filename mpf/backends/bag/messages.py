"""ROS 1 messages of bags through rosbags' Noetic typestore (no ROS installation needed).

Encoders build the messages ``mpf record`` writes; decoders turn the messages a bag
holds into mpf types. Message type names are rosbags' ("sensor_msgs/msg/Image"); stamps
are float seconds in mpf and integer nanoseconds in the bag (``to_ns``). Quaternions are
(x, y, z, w) as in geometry_msgs.
"""
from __future__ import annotations

import math
from functools import lru_cache

import cv2
import numpy as np

from mpf.backends.topics import pack_rows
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
    """The ROS 1 Noetic typestore plus tf2_msgs/TFMessage (which rosbags lacks)."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC)
    store.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", TF))
    return store


def _t(name: str):
    return typestore().types[name]


def to_ns(t: float) -> int:
    """Seconds -> integer nanoseconds (rounded)."""
    return int(round(t * 1e9))


def stamp_ns(header) -> int:
    """A std_msgs/Header's stamp in nanoseconds."""
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def header(t: float, frame_id: str):
    ns = to_ns(t)
    time = _t("builtin_interfaces/msg/Time")(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
    return _t("std_msgs/msg/Header")(seq=0, stamp=time, frame_id=frame_id)


def yaw_quaternion(yaw: float) -> tuple[float, float, float, float]:
    """Rotation about z by ``yaw`` (rad) as (x, y, z, w)."""
    return 0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)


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


def _pose(x: float, y: float, z: float, q) -> object:
    return _t("geometry_msgs/msg/Pose")(position=_t("geometry_msgs/msg/Point")(x=x, y=y, z=z),
                                        orientation=_t("geometry_msgs/msg/Quaternion")(
                                            x=q[0], y=q[1], z=q[2], w=q[3]))


def _vector(x: float = 0.0, y: float = 0.0, z: float = 0.0):
    return _t("geometry_msgs/msg/Vector3")(x=x, y=y, z=z)


# ---- encoders ---------------------------------------------------------------------

def compressed_image(rgb: np.ndarray, t: float, frame_id: str, quality: int):
    """(H, W, 3) uint8 RGB -> sensor_msgs/CompressedImage, format "jpeg"."""
    ok, data = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR),
                            [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
    if not ok:
        raise ValueError("JPEG encoding failed")
    return _t(COMPRESSED_IMAGE)(header=header(t, frame_id), format="jpeg", data=data.ravel())


def camera_info(k: CameraIntrinsics, t: float, frame_id: str):
    """sensor_msgs/CameraInfo of pinhole intrinsics: plumb_bob with zero distortion."""
    kmat = k.matrix()
    p = np.hstack([kmat, np.zeros((3, 1))])
    roi = _t("sensor_msgs/msg/RegionOfInterest")(x_offset=0, y_offset=0, height=0, width=0,
                                                 do_rectify=False)
    return _t(CAMERA_INFO)(header=header(t, frame_id), height=k.height, width=k.width,
                           distortion_model="plumb_bob", D=np.zeros(5), K=kmat.ravel(),
                           R=np.eye(3).ravel(), P=p.ravel(), binning_x=0, binning_y=0, roi=roi)


def odometry(t: float, frame_id: str, child_frame_id: str, pose: Pose2D, v: float, w: float):
    """nav_msgs/Odometry of a planar pose (m, rad) and body rates (m/s, rad/s); zero covariances."""
    cov = np.zeros(36)
    return _t(ODOMETRY)(
        header=header(t, frame_id), child_frame_id=child_frame_id,
        pose=_t("geometry_msgs/msg/PoseWithCovariance")(
            pose=_pose(pose.x, pose.y, 0.0, yaw_quaternion(pose.yaw)), covariance=cov),
        twist=_t("geometry_msgs/msg/TwistWithCovariance")(
            twist=_t("geometry_msgs/msg/Twist")(linear=_vector(x=v), angular=_vector(z=w)),
            covariance=cov))


def tf_message(t: float, transforms: list[tuple[str, str, np.ndarray, tuple]]):
    """tf2_msgs/TFMessage of (parent, child, (3,) translation m, (x, y, z, w)) transforms."""
    stamped = []
    for parent, child, translation, q in transforms:
        tr = _t("geometry_msgs/msg/Transform")(
            translation=_vector(*map(float, translation)),
            rotation=_t("geometry_msgs/msg/Quaternion")(x=q[0], y=q[1], z=q[2], w=q[3]))
        stamped.append(_t("geometry_msgs/msg/TransformStamped")(
            header=header(t, parent), child_frame_id=child, transform=tr))
    return _t(TF)(transforms=stamped)


def pose_array(t: float, frame_id: str, poses: list[Pose2D]):
    """geometry_msgs/PoseArray of planar poses (z = 0)."""
    return _t(POSE_ARRAY)(header=header(t, frame_id),
                          poses=[_pose(p.x, p.y, 0.0, yaw_quaternion(p.yaw)) for p in poses])


def rows_cloud(rows: np.ndarray, names: tuple[str, ...], t: float, frame_id: str):
    """sensor_msgs/PointCloud2 of (N, F) float32 rows (mpf.backends.topics layout)."""
    body = pack_rows(rows, names)
    fields = [_t("sensor_msgs/msg/PointField")(name=n, offset=o, datatype=d, count=c)
              for n, o, d, c in body.pop("fields")]
    body["data"] = np.frombuffer(body["data"], dtype=np.uint8)
    return _t(POINT_CLOUD)(header=header(t, frame_id), fields=fields, **body)


def string(text: str):
    return _t(STRING)(data=text)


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
    """sensor_msgs/CameraInfo -> pinhole intrinsics (distortion ignored).

    Raises ValueError when K holds no focal length or the size is zero.
    """
    k = np.asarray(msg.K, float)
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
