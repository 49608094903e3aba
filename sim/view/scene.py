"""The 3-D side of the live view as Foxglove SDK messages: the transform tree and the
scene of one capture.

Frames are the bags' (``mpf.backends.topics``, REP-103): ``map`` is the simulator's
world frame, ``odom`` the wheel odometry's, then ``base_link``, ``camera_link`` and
``camera_color_optical_frame``. ``map -> odom`` is the odometry's drift (the true pose
composed with the inverse odometry pose), so base_link in map is the true pose while the
target estimate, given in odom, shows where the robot believes the target is.
"""
from __future__ import annotations

import math

import numpy as np
from foxglove.messages import (Color, CylinderPrimitive, FrameTransform, FrameTransforms, LinePrimitive,
                               LinePrimitiveLineType, Point3, Pose, Quaternion, SceneEntity, SceneUpdate,
                               TextPrimitive, Timestamp, Vector3)

from mpf.backends import topics as T
from mpf.backends.bag.annotations import PERSON_COLOUR, TARGET_COLOUR
from mpf.backends.bag.messages import matrix_quaternion
from mpf.backends.encode import yaw_quaternion
from mpf.camera import OPTICAL_FROM_LINK, CameraModel
from mpf.pipeline import PipelineOutput
from mpf.types import Pose2D
from sim.backend import Capture
from sim.metrics import BODY_RADIUS
from sim.video import person_colour

PERSON_HEIGHT = 1.7
"""Height (m) of the cylinder drawn for a person."""
FRUSTUM_DEPTH = 4.0
"""How far (m, along the optical axis) the drawn camera frustum reaches."""
ESTIMATE_COLOUR = (1.0, 1.0, 1.0, 0.8)
OBSTACLE_COLOUR = (0.55, 0.6, 0.7, 1.0)
ROBOT_COLOUR = (0.2, 0.5, 1.0, 1.0)
LINE_WIDTH = 0.03
"""Line thickness (m)."""


def colour(rgba) -> Color:
    r, g, b, a = map(float, rgba)
    return Color(r=r, g=g, b=b, a=a)


def transform(stamp: Timestamp, parent: str, child: str, translation, quaternion) -> FrameTransform:
    """``child`` in ``parent``: (3,) translation (m), quaternion (x, y, z, w)."""
    x, y, z = map(float, translation)
    qx, qy, qz, qw = quaternion
    return FrameTransform(timestamp=stamp, parent_frame_id=parent, child_frame_id=child,
                          translation=Vector3(x=x, y=y, z=z), rotation=Quaternion(x=qx, y=qy, z=qz, w=qw))


def planar(stamp: Timestamp, parent: str, child: str, pose: Pose2D) -> FrameTransform:
    return transform(stamp, parent, child, (pose.x, pose.y, 0.0), yaw_quaternion(pose.yaw))


def drift(true: Pose2D, odom: Pose2D) -> Pose2D:
    """The odom frame in the world frame: ``true`` (base_link in world) composed with the
    inverse of ``odom`` (base_link in odom)."""
    yaw = true.yaw - odom.yaw
    c, s = math.cos(yaw), math.sin(yaw)
    return Pose2D(true.x - (c * odom.x - s * odom.y), true.y - (s * odom.x + c * odom.y), yaw)


def transforms(capture: Capture, camera: CameraModel, stamp: Timestamp) -> FrameTransforms:
    """map -> odom -> base_link -> camera_link -> camera_color_optical_frame at the capture."""
    mount = camera.mount
    return FrameTransforms(transforms=[
        planar(stamp, T.WORLD_FRAME, T.ODOM_FRAME, drift(capture.robot_pose, capture.odom.pose)),
        planar(stamp, T.ODOM_FRAME, T.BASE_FRAME, capture.odom.pose),
        transform(stamp, T.BASE_FRAME, T.CAMERA_FRAME, mount.translation(), matrix_quaternion(mount.rotation())),
        transform(stamp, T.CAMERA_FRAME, T.OPTICAL_FRAME, np.zeros(3), matrix_quaternion(OPTICAL_FROM_LINK.T))])


def points(xyz) -> list[Point3]:
    return [Point3(x=float(x), y=float(y), z=float(z)) for x, y, z in np.reshape(xyz, (-1, 3))]


def outline(polygon: np.ndarray, height: float, rgba) -> LinePrimitive:
    """(K, 2) floor polygon (m) as line-list edges: its floor outline and, for a
    ``height`` > 0 (m), its top outline and vertical edges."""
    floor = np.column_stack([polygon, np.zeros(len(polygon))])
    segments = [np.stack([floor, np.roll(floor, -1, axis=0)], axis=1)]
    if height > 0:
        top = floor + [0.0, 0.0, height]
        segments += [np.stack([top, np.roll(top, -1, axis=0)], axis=1), np.stack([floor, top], axis=1)]
    return LinePrimitive(type=LinePrimitiveLineType.LineList, thickness=LINE_WIDTH, points=points(segments),
                         color=colour(rgba))


def at(x: float, y: float, z: float) -> Pose:
    return Pose(position=Vector3(x=float(x), y=float(y), z=float(z)), orientation=Quaternion(w=1.0))


def person(x: float, y: float, rgba, label: str) -> tuple[CylinderPrimitive, TextPrimitive]:
    """A standing person at (x, y) (m): a cylinder and its label above it."""
    return (CylinderPrimitive(pose=at(x, y, PERSON_HEIGHT / 2), bottom_scale=1.0, top_scale=1.0,
                              size=Vector3(x=2 * BODY_RADIUS, y=2 * BODY_RADIUS, z=PERSON_HEIGHT),
                              color=colour(rgba)),
            TextPrimitive(pose=at(x, y, PERSON_HEIGHT + 0.2), billboard=True, font_size=14.0,
                          scale_invariant=True, color=colour(rgba), text=label))


def frustum(camera: CameraModel) -> LinePrimitive:
    """The image's corner rays in the optical frame (z forward, m), out to FRUSTUM_DEPTH."""
    k = camera.intrinsics
    corners = [((u - k.cx) / k.fx * FRUSTUM_DEPTH, (v - k.cy) / k.fy * FRUSTUM_DEPTH, FRUSTUM_DEPTH)
               for u, v in ((0, 0), (k.width, 0), (k.width, k.height), (0, k.height))]
    rays = [p for corner in corners for p in ((0.0, 0.0, 0.0), corner)]
    rim = [p for i in range(4) for p in (corners[i], corners[(i + 1) % 4])]
    return LinePrimitive(type=LinePrimitiveLineType.LineList, thickness=LINE_WIDTH / 2, points=points(rays + rim),
                         color=colour(ROBOT_COLOUR))


class SceneBuilder:
    """The scene of one capture: floor plan (obstacle ``polygons`` with ``heights``, m,
    world frame), the robot (``footprint``: (4, 2) base_link corners, m), the camera
    frustum, the people by ``names`` (the true target, index ``target_index``, in green),
    and the pipeline's tracks and target estimate (odom frame)."""

    def __init__(self, polygons: list[np.ndarray], heights: list[float], footprint: np.ndarray,
                 camera: CameraModel, names: list[str], target_index: int):
        self.floor = [outline(p, h, OBSTACLE_COLOUR) for p, h in zip(polygons, heights, strict=True)]
        self.robot = outline(footprint, 0.3, ROBOT_COLOUR)
        self.frustum = frustum(camera)
        self.names, self.target_index = names, target_index

    def update(self, capture: Capture, output: PipelineOutput | None, stamp: Timestamp) -> SceneUpdate:
        people = []
        for i, (name, state) in enumerate(zip(self.names, capture.people)):
            target = i == self.target_index
            rgba = TARGET_COLOUR if target else tuple(c / 255 for c in person_colour(i)) + (0.8,)
            people += person(state.pose.x, state.pose.y, rgba, f"{name} (true target)" if target else name)
        estimates = []
        if output is not None:
            target_id = output.target.track_id if output.target is not None else None
            for track in output.tracks:
                if track.confirmed:
                    rgba = ESTIMATE_COLOUR if track.id == target_id else PERSON_COLOUR[:3] + (0.5,)
                    label = f"estimate #{track.id}" if track.id == target_id else f"#{track.id}"
                    estimates += person(*track.position, rgba, label)

        def entity(frame_id: str, name: str, **primitives) -> SceneEntity:
            return SceneEntity(timestamp=stamp, frame_id=frame_id, id=name, **primitives)

        return SceneUpdate(entities=[
            entity(T.WORLD_FRAME, "floor_plan", lines=self.floor),
            entity(T.WORLD_FRAME, "people", cylinders=people[0::2], texts=people[1::2]),
            entity(T.BASE_FRAME, "robot", lines=[self.robot]),
            entity(T.OPTICAL_FRAME, "camera_frustum", lines=[self.frustum]),
            entity(T.ODOM_FRAME, "tracks", cylinders=estimates[0::2], texts=estimates[1::2])])
