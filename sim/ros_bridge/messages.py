"""rospy messages of the simulated Dingo + RealSense (the ROS 1 counterparts of
mpf.backends.bag.messages' encoders). Stamps are sim time (s)."""
from __future__ import annotations

import cv2
import numpy as np
import rospy
from geometry_msgs.msg import Point, Pose, PoseArray, Quaternion, TransformStamped, Vector3
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, PointCloud2, PointField
from std_msgs.msg import Header
from tf2_msgs.msg import TFMessage

from mpf.backends.bag.messages import yaw_quaternion
from mpf.backends.ros.convert import camera_info_fields, image_to_fields, time_fields
from mpf.backends.topics import pack_rows
from mpf.camera import CameraIntrinsics
from mpf.types import Pose2D


def stamp(t: float) -> rospy.Time:
    return rospy.Time(*time_fields(t))


def header(t: float, frame_id: str) -> Header:
    return Header(stamp=stamp(t), frame_id=frame_id)


def clock(t: float) -> Clock:
    return Clock(clock=stamp(t))


def image(rgb: np.ndarray, t: float, frame_id: str) -> Image:
    return Image(header=header(t, frame_id), **image_to_fields(rgb))


def compressed_image(rgb: np.ndarray, t: float, frame_id: str, quality: int = 90) -> CompressedImage:
    ok, data = cv2.imencode(".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not ok:
        raise ValueError("JPEG encoding failed")
    return CompressedImage(header=header(t, frame_id), format="jpeg", data=data.tobytes())


def camera_info(k: CameraIntrinsics, t: float, frame_id: str) -> CameraInfo:
    return CameraInfo(header=header(t, frame_id), **camera_info_fields(k))


def _pose(p: Pose2D) -> Pose:
    return Pose(position=Point(p.x, p.y, 0.0), orientation=Quaternion(*yaw_quaternion(p.yaw)))


def odometry(t: float, frame_id: str, child: str, pose: Pose2D, v: float, w: float) -> Odometry:
    msg = Odometry(header=header(t, frame_id), child_frame_id=child)
    msg.pose.pose = _pose(pose)
    msg.twist.twist.linear.x, msg.twist.twist.angular.z = v, w
    return msg


def tf_message(t: float, transforms: list[tuple[str, str, np.ndarray, tuple]]) -> TFMessage:
    """(parent, child, (3,) translation m, (x, y, z, w)) transforms."""
    out = []
    for parent, child, translation, q in transforms:
        ts = TransformStamped(header=header(t, parent), child_frame_id=child)
        ts.transform.translation = Vector3(*map(float, translation))
        ts.transform.rotation = Quaternion(*q)
        out.append(ts)
    return TFMessage(transforms=out)


def pose_array(t: float, frame_id: str, poses: list[Pose2D]) -> PoseArray:
    return PoseArray(header=header(t, frame_id), poses=[_pose(p) for p in poses])


def rows_cloud(rows: np.ndarray, names: tuple[str, ...], t: float, frame_id: str) -> PointCloud2:
    """(N, F) float32 rows in the mpf.backends.topics layout."""
    body = pack_rows(rows, names)
    fields = [PointField(name=n, offset=o, datatype=d, count=c) for n, o, d, c in body.pop("fields")]
    return PointCloud2(header=header(t, frame_id), fields=fields, **body)
