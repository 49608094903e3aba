"""Camera frames of a bag with everything recorded alongside them.

One image topic (sensor_msgs/CompressedImage jpeg/png, or sensor_msgs/Image rgb8,
bgr8, mono8) gives the frames, stamped with their header stamps. Each frame gets:
- intrinsics from the latest camera_info at or before its stamp (the first one for
  frames before it), else from a fallback camera;
- the camera mount from /tf_static (base_link -> ... -> the camera_info frame), else the
  fallback's;
- odometry interpolated at its stamp from the odometry topic (held at the ends);
- recorded detections and ground truth with the same header stamp, when present.
The side topics are read in a first pass (they are small); images stream in a second.
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from typing import Iterator

import numpy as np

from mpf.backends import topics as T
from mpf.backends.bag import messages as M
from mpf.backends.bag.reader import BagFile
from mpf.camera import OPTICAL_FROM_LINK, CameraIntrinsics, CameraModel, CameraMount, d435i_intrinsics
from mpf.configio import ConfigError
from mpf.tracker.geometry import odom_to_base
from mpf.types import Detection, Frame, Odometry, Pose2D

SKIPPED_TOPIC_PARTS = ("depth", "infra", T.DEBUG_IMAGE)
"""Image topics never picked automatically (depth and infrared streams, the debug image)."""


@dataclass(frozen=True)
class FrameTruth:
    """Ground truth of one frame of a recorded episode (``mpf record``).

    names : person names in scenario order; ``target`` indexes them.
    boxes : (P, 4) visible boxes [u_tl, v_tl, u_br, v_br] px; a zero row = not in view.
    visible_fraction : (P,) visible share of each silhouette in [0, 1].
    people : world (map) poses of the people at the frame's stamp, or None if not recorded.
    robot : world pose of base_link at the frame's stamp, or None if not recorded.
    """

    names: tuple[str, ...]
    target: int
    boxes: np.ndarray
    visible_fraction: np.ndarray
    people: tuple[Pose2D, ...] | None
    robot: Pose2D | None

    def box(self, index: int) -> np.ndarray | None:
        """Person ``index``'s visible box, or None when not in view."""
        box = self.boxes[index]
        return box.copy() if np.any(box) else None

    @property
    def target_box(self) -> np.ndarray | None:
        return self.box(self.target)

    def target_in_base(self) -> np.ndarray | None:
        """(2,) true target position in base_link (m), or None without poses."""
        if self.people is None or self.robot is None:
            return None
        person = self.people[self.target]
        return odom_to_base(np.array([person.x, person.y]), self.robot)[0]


@dataclass(frozen=True)
class BagFrame:
    """A frame (``frame.seq`` = index of its image message in the topic) and what was
    recorded with it: detections (None if none were recorded) and ground truth."""

    frame: Frame
    detections: list[Detection] | None
    truth: FrameTruth | None


def image_topics(bag: BagFile) -> list[str]:
    """Colour image topics of the bag (any image type, depth/infra/debug excluded)."""
    return sorted(n for n, i in bag.topics.items()
                  if i.msgtype in M.IMAGE_TYPES and not any(p in n for p in SKIPPED_TOPIC_PARTS))


def pick_image_topic(bag: BagFile, requested: str | None) -> str:
    """``requested`` if the bag has it as an image topic, else the only colour image topic."""
    if requested is not None:
        bag.require({requested: M.IMAGE_TYPES}, "--image-topic")
        return requested
    found = image_topics(bag)
    if len(found) != 1:
        what = "no colour image topic" if not found else f"several image topics ({', '.join(found)})"
        raise ConfigError(str(bag.path), "", f"{what}; pick one with --image-topic; "
                          f"the bag has: {bag.describe()}")
    return found[0]


def interpolate_odometry(stamps: list[int], odoms: list[Odometry], t_ns: int) -> Odometry:
    """Odometry at ``t_ns`` (ns): linear between the neighbours (yaw the short way round),
    the first or last one outside their span; stamped ``t_ns``."""
    t = t_ns * 1e-9
    i = bisect.bisect_left(stamps, t_ns)
    if i < len(stamps) and stamps[i] == t_ns:
        a, b, s = odoms[i], odoms[i], 0.0
    elif i == 0 or i == len(stamps):
        a = b = odoms[min(i, len(stamps) - 1)]
        s = 0.0
    else:
        a, b = odoms[i - 1], odoms[i]
        s = (t_ns - stamps[i - 1]) / (stamps[i] - stamps[i - 1])
    yaw = math.remainder(a.pose.yaw + s * math.remainder(b.pose.yaw - a.pose.yaw, 2 * math.pi), 2 * math.pi)
    return Odometry(t, Pose2D(a.pose.x + s * (b.pose.x - a.pose.x), a.pose.y + s * (b.pose.y - a.pose.y), yaw),
                    a.v + s * (b.v - a.v), a.w + s * (b.w - a.w))


def rpy(r: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) of R = Rz(yaw) Ry(pitch) Rx(roll) (rad)."""
    return (math.atan2(r[2, 1], r[2, 2]), math.asin(max(-1.0, min(1.0, -r[2, 0]))),
            math.atan2(r[1, 0], r[0, 0]))


def mount_from_tf(static: dict[str, tuple[str, np.ndarray, np.ndarray]], optical: str) -> CameraMount | None:
    """camera_link pose in base_link from static transforms (child -> (parent, R, t)),
    walking up from the optical frame; None when the chain does not reach base_link."""
    rot, trans, frame = np.eye(3), np.zeros(3), optical
    for _ in range(len(static) + 1):
        if frame == T.BASE_FRAME:
            link = rot @ OPTICAL_FROM_LINK  # camera_link axes from the optical ones
            roll, pitch, yaw = rpy(link)
            return CameraMount(*map(float, trans), roll=roll, pitch=pitch, yaw=yaw)
        if frame not in static:
            return None
        parent, r, t = static[frame]
        rot, trans, frame = r @ rot, r @ trans + t, parent
    return None


class BagFrames:
    """Iterable of BagFrame over one image topic of an open bag.

    ``intrinsics`` and ``mount`` are the fallbacks when the bag lacks camera_info or a
    base_link -> camera transform in /tf_static; without them the D435i factory
    intrinsics at the image's size and the default mount (0.88 m high, level) are used.
    ``warnings`` says which fallbacks apply.
    """

    def __init__(self, bag: BagFile, image_topic: str | None = None, intrinsics: CameraIntrinsics | None = None,
                 mount: CameraMount | None = None):
        self.bag = bag
        self.image_topic = pick_image_topic(bag, image_topic)
        self.count = bag.topics[self.image_topic].count
        self.warnings: list[str] = []
        self._fallback_intrinsics, self._fallback_mount = intrinsics, mount
        self._infos: list[tuple[int, CameraIntrinsics]] = []
        self._info_frame: str | None = None
        self._odom_stamps: list[int] = []
        self._odoms: list[Odometry] = []
        self._static: dict[str, tuple[str, np.ndarray, np.ndarray]] = {}
        self._detections: dict[int, np.ndarray] = {}
        self._boxes: dict[int, np.ndarray] = {}
        self._people: dict[int, tuple[Pose2D, ...]] = {}
        self._robot: dict[int, Pose2D] = {}
        self._names: tuple[str, ...] | None = None
        self._target: str | None = None
        self._read_side_topics()
        self.has_detections = bag.has(T.DETECTIONS, (M.POINT_CLOUD,))
        self.names = self._names
        self.target_index = self._resolve_target()
        self.mount = self._mount()
        if not self._infos:
            self.warnings.append("no camera_info: intrinsics from --camera" if intrinsics is not None else
                                 "no camera_info: using the D435i factory intrinsics at the image size")
        if not self._odoms:
            self.warnings.append(f"no {T.ODOMETRY}: the robot is taken as standing still")

    @property
    def has_truth(self) -> bool:
        return self.target_index is not None

    def _read_side_topics(self) -> None:
        handlers = {M.CAMERA_INFO: self._on_info, M.ODOMETRY: self._on_odometry, M.TF: self._on_tf,
                    M.POINT_CLOUD: self._on_cloud, M.POSE_ARRAY: self._on_people, M.STRING: self._on_string}
        wanted = {T.ODOMETRY, "/tf_static", T.DETECTIONS, T.GT_BOXES, T.GT_PEOPLE,
                  T.GT_ROBOT, T.GT_PEOPLE_NAMES, T.GT_TARGET, *self._info_topics()}
        for topic, msgtype, msg in self.bag.messages(sorted(wanted & set(self.bag.topics))):
            handler = handlers.get(msgtype)
            try:
                if handler is None:
                    raise ValueError(f"unexpected type {msgtype}")
                handler(topic, msg)
            except (ValueError, IndexError):
                self.bag.skip(topic)
        order = np.argsort(self._odom_stamps, kind="stable")
        self._odom_stamps = [self._odom_stamps[i] for i in order]
        self._odoms = [self._odoms[i] for i in order]
        self._infos.sort(key=lambda item: item[0])
        self._info_stamps = [s for s, _ in self._infos]

    def _info_topics(self) -> list[str]:
        """camera_info topics next to the image topic (…/color/camera_info for
        …/color/image_raw[/compressed]), else the default one."""
        folder = self.image_topic.removesuffix("/compressed").rsplit("/", 1)[0]
        near = [n for n, i in self.bag.topics.items()
                if i.msgtype == M.CAMERA_INFO and n.rsplit("/", 1)[0] == folder]
        return near or [T.CAMERA_INFO]

    def _on_info(self, topic: str, msg) -> None:
        self._info_frame = msg.header.frame_id
        self._infos.append((M.stamp_ns(msg.header), M.intrinsics_from_info(msg)))

    def _on_odometry(self, topic: str, msg) -> None:
        odom = M.odometry_from_msg(msg)
        if topic == T.GT_ROBOT:
            self._robot[M.stamp_ns(msg.header)] = odom.pose
        else:
            self._odom_stamps.append(M.stamp_ns(msg.header))
            self._odoms.append(odom)

    def _on_tf(self, topic: str, msg) -> None:
        for tr in msg.transforms:
            t = tr.transform.translation
            self._static[tr.child_frame_id] = (tr.header.frame_id, M.quaternion_matrix(tr.transform.rotation),
                                               np.array([t.x, t.y, t.z]))

    def _on_cloud(self, topic: str, msg) -> None:
        stamp = M.stamp_ns(msg.header)
        if topic == T.DETECTIONS:
            self._detections[stamp] = T.unpack_rows(msg, T.DETECTION_FIELDS)
        else:
            self._boxes[stamp] = T.unpack_rows(msg, T.GT_BOX_FIELDS)

    def _on_people(self, topic: str, msg) -> None:
        self._people[M.stamp_ns(msg.header)] = tuple(M.poses_from_array(msg))

    def _on_string(self, topic: str, msg) -> None:
        if topic == T.GT_PEOPLE_NAMES:
            self._names = tuple(n.strip() for n in msg.data.split(","))
        else:
            self._target = msg.data.strip()

    def _resolve_target(self) -> int | None:
        if self._names is None or self._target is None or not self._boxes:
            return None
        if self._target not in self._names:
            raise ConfigError(str(self.bag.path), T.GT_TARGET,
                              f"target {self._target!r} is not in {T.GT_PEOPLE_NAMES} ({', '.join(self._names)})")
        return self._names.index(self._target)

    def _mount(self) -> CameraMount:
        optical = self._info_frame or T.OPTICAL_FRAME
        mount = mount_from_tf(self._static, optical)
        if mount is not None:
            return mount
        if self._fallback_mount is not None:
            self.warnings.append(f"no /tf_static {T.BASE_FRAME} -> {optical}: camera mount from --camera")
            return self._fallback_mount
        self.warnings.append(f"no /tf_static {T.BASE_FRAME} -> {optical}: camera mount 0.88 m high, level")
        return CameraMount()

    def _intrinsics(self, t_ns: int, image: np.ndarray) -> CameraIntrinsics:
        if self._infos:
            i = bisect.bisect_right(self._info_stamps, t_ns)
            return self._infos[max(i - 1, 0)][1]
        if self._fallback_intrinsics is not None:
            return self._fallback_intrinsics
        h, w = image.shape[:2]
        try:
            return d435i_intrinsics(w, h)
        except ValueError as exc:
            raise ConfigError(str(self.bag.path), self.image_topic, f"{exc}; give the intrinsics with --camera") from None

    def _odometry(self, t_ns: int) -> Odometry:
        if not self._odoms:
            return Odometry(t_ns * 1e-9, Pose2D(0.0, 0.0, 0.0), 0.0, 0.0)
        return interpolate_odometry(self._odom_stamps, self._odoms, t_ns)

    def _truth(self, t_ns: int) -> FrameTruth | None:
        rows = self._boxes.get(t_ns)
        if self.target_index is None or rows is None:
            return None
        n = len(self.names)
        boxes, visible = np.zeros((n, 4)), np.zeros(n)
        for row in rows:
            k = int(row[0])
            if 0 <= k < n:
                boxes[k], visible[k] = row[1:5], row[5]
        people = self._people.get(t_ns)
        if people is not None and len(people) != n:
            people = None
        return FrameTruth(self.names, self.target_index, boxes, visible, people, self._robot.get(t_ns))

    def __len__(self) -> int:
        return self.count

    def __iter__(self) -> Iterator[BagFrame]:
        seq = -1
        for _, msgtype, msg in self.bag.messages([self.image_topic]):
            seq += 1
            try:
                image = M.decode_image(msg, msgtype)
            except ValueError:
                self.bag.skip(self.image_topic)
                continue
            t_ns = M.stamp_ns(msg.header)
            camera = CameraModel(self._intrinsics(t_ns, image), self.mount)
            frame = Frame(image, t_ns * 1e-9, seq, camera, self._odometry(t_ns))
            rows = self._detections.get(t_ns)
            yield BagFrame(frame, T.rows_to_detections(rows) if rows is not None else None, self._truth(t_ns))
