"""ROS 1 names shared by the robot node, the simulator's ROS bridge and recorded bags.

Defaults follow the Dingo (REP-103/105 frames, /cmd_vel, /odometry/filtered) and the
realsense2_camera driver (/camera/color/...). Everything here is a default: the robot
config can rename any topic or frame.

Two per-frame lists travel as sensor_msgs/PointCloud2 with one float32 "point" per row
and the named fields below (height 1, width N, little-endian, dense), stamped with the
image's capture time in the colour optical frame, so that they are self-describing and
synchronise with the image by stamp:

- detections (``DETECTIONS``): one row per detected person, ``DETECTION_FIELDS``: box
  corners (px), score in [0, 1], and neck / left ankle / right ankle keypoints
  (u, v px, visible 0 or 1; all zero when the detector gives no keypoints);
- ground-truth boxes (``GT_BOXES``): one row per scenario person (index into the
  ``GT_PEOPLE_NAMES`` list), ``GT_BOX_FIELDS``: visible box corners (px, zeros when not
  in view) and the visible fraction of the body's silhouette in [0, 1].
"""
from __future__ import annotations

import numpy as np

from mpf.types import Detection

# Camera (realsense2_camera) and base (Dingo).
IMAGE = "/camera/color/image_raw"
COMPRESSED_IMAGE = IMAGE + "/compressed"
CAMERA_INFO = "/camera/color/camera_info"
ODOMETRY = "/odometry/filtered"
CMD_VEL = "/cmd_vel"
E_STOP = "/e_stop"

# The MPF node's own topics.
PAUSE = "/mpf/pause"
TARGET = "/mpf/target"
REID_STATE = "/mpf/reid_state"
DEBUG_IMAGE = "/mpf/debug_image"
DETECTIONS = "/mpf/detections"

# Ground truth (simulator and recorded episodes only). GT_TARGET and GT_PEOPLE_NAMES are
# latched std_msgs/String: the target's name, and every name comma-separated in scenario
# (GT_BOXES person index) order.
GT_TARGET = "/ground_truth/target"
GT_PEOPLE_NAMES = "/ground_truth/people_names"
GT_PEOPLE = "/ground_truth/people"
GT_BOXES = "/ground_truth/boxes"
GT_ROBOT = "/ground_truth/robot"

# foxglove_msgs/ImageAnnotations of the two box lists above (recorded bags), stamped like
# the image, so that Foxglove's image panel draws them.
DETECTION_ANNOTATIONS = DETECTIONS + "/annotations"
GT_BOX_ANNOTATIONS = GT_BOXES + "/annotations"

# Test hook of `mpf sim-ros`: std_msgs/Bool, false stops the camera stream (image,
# camera_info, detections) as a dead driver would, true restarts it.
SIM_CAMERA_ENABLED = "/sim/camera_enabled"

# Frames.
WORLD_FRAME = "map"
ODOM_FRAME = "odom"
BASE_FRAME = "base_link"
CAMERA_FRAME = "camera_link"
OPTICAL_FRAME = "camera_color_optical_frame"

DETECTION_FIELDS = ("x1", "y1", "x2", "y2", "score",
                    "neck_u", "neck_v", "neck_visible",
                    "l_ankle_u", "l_ankle_v", "l_ankle_visible",
                    "r_ankle_u", "r_ankle_v", "r_ankle_visible")
GT_BOX_FIELDS = ("person", "x1", "y1", "x2", "y2", "visible_fraction")

FLOAT32 = 7
"""sensor_msgs/PointField datatype code of float32."""


def pack_rows(rows: np.ndarray, names: tuple[str, ...]) -> dict:
    """(N, F) rows -> the PointCloud2 body (every field but header) as plain values.

    ``fields`` is a list of (name, offset, datatype, count); the caller builds PointField
    messages of its own library (rospy or rosbags) from them.
    """
    rows = np.asarray(rows, dtype="<f4").reshape(-1, len(names))
    step = 4 * len(names)
    return dict(height=1, width=len(rows),
                fields=[(name, 4 * i, FLOAT32, 1) for i, name in enumerate(names)],
                is_bigendian=False, point_step=step, row_step=step * len(rows),
                data=rows.tobytes(), is_dense=True)


def unpack_rows(msg, names: tuple[str, ...]) -> np.ndarray:
    """A PointCloud2 message (any library) -> (N, F) float32 rows in ``names`` order.

    Raises ValueError when a field is missing or not float32, or the data size is wrong.
    """
    fields = {f.name: f for f in msg.fields}
    missing = [n for n in names if n not in fields]
    if missing:
        raise ValueError(f"PointCloud2 lacks fields {missing}; has {sorted(fields)}")
    if any(fields[n].datatype != FLOAT32 for n in names):
        raise ValueError("PointCloud2 fields must be float32")
    count = int(msg.width) * int(msg.height)
    data = bytes(msg.data)
    if len(data) != count * int(msg.point_step):
        raise ValueError(f"PointCloud2 data holds {len(data)} bytes, expected "
                         f"{count} x {msg.point_step}")
    raw = np.frombuffer(data, dtype=np.uint8).reshape(count, int(msg.point_step))
    order = ">f4" if msg.is_bigendian else "<f4"
    out = np.empty((count, len(names)), dtype=np.float32)
    for i, name in enumerate(names):
        offset = int(fields[name].offset)
        out[:, i] = raw[:, offset:offset + 4].copy().view(order).ravel()
    return out


def detections_to_rows(detections: list[Detection]) -> np.ndarray:
    """Detections -> (N, 14) rows in DETECTION_FIELDS order."""
    rows = np.zeros((len(detections), len(DETECTION_FIELDS)), dtype=np.float32)
    for row, det in zip(rows, detections):
        row[:4] = det.box
        row[4] = det.score
        if det.keypoints is not None:
            row[5:] = np.asarray(det.keypoints, dtype=np.float32).ravel()
    return rows


def rows_to_detections(rows: np.ndarray) -> list[Detection]:
    """(N, 14) rows -> detections; all-zero keypoint columns mean no keypoints."""
    out = []
    for row in np.asarray(rows, dtype=float):
        keypoints = row[5:].reshape(3, 3).copy() if np.any(row[5:]) else None
        out.append(Detection(box=row[:4].copy(), score=float(row[4]), keypoints=keypoints))
    return out
