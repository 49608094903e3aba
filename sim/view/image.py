"""The camera side of the live view as Foxglove SDK messages: the image, its calibration
and the pipeline's boxes as image annotations (pixels u right, v down; boxes
[u_tl, v_tl, u_br, v_br]).

The annotations are built by the bags' ``mpf.backends.bag.foxglove.image_annotations``
with the SDK's message classes in place of a rosbags typestore (``SDK_TYPES``), so a
live view and a recorded bag draw the same outlines, labels and colours.
"""
from __future__ import annotations

import numpy as np
from foxglove.messages import (CameraCalibration, Color, ImageAnnotations, Point2, PointsAnnotation,
                               PointsAnnotationType, RawImage, TextAnnotation, Timestamp)

from mpf.backends.bag import foxglove as bag_foxglove
from mpf.backends.bag.annotations import DETECTION_COLOUR, PERSON_COLOUR, TARGET_COLOUR
from mpf.camera import CameraIntrinsics
from mpf.pipeline import PipelineOutput
from mpf.video import seen_tracks


class SdkTypes:
    """A stand-in for a rosbags typestore: ``types[name](**fields)`` makes the SDK's
    message of the same name (the bag builder only draws closed outlines: LINE_LOOP)."""

    types = {
        "foxglove_msgs/msg/Color": lambda r, g, b, a: Color(r=r, g=g, b=b, a=a),
        "foxglove_msgs/msg/Point2": Point2,
        "foxglove_msgs/msg/PointsAnnotation": lambda type, **fields: PointsAnnotation(
            type=PointsAnnotationType.LineLoop, **fields),
        "foxglove_msgs/msg/TextAnnotation": TextAnnotation,
        bag_foxglove.IMAGE_ANNOTATIONS: ImageAnnotations,
    }


SDK_TYPES = SdkTypes()


def raw_image(rgb: np.ndarray, stamp: Timestamp, frame_id: str) -> RawImage:
    """(H, W, 3) uint8 RGB -> RawImage rgb8."""
    height, width = rgb.shape[:2]
    return RawImage(timestamp=stamp, frame_id=frame_id, width=width, height=height, encoding="rgb8",
                    step=3 * width, data=np.ascontiguousarray(rgb).tobytes())


def calibration(k: CameraIntrinsics, stamp: Timestamp, frame_id: str) -> CameraCalibration:
    """The pinhole intrinsics (no distortion) in the optical frame ``frame_id``; Foxglove's
    3-D panel draws the camera frustum from it."""
    K = [k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0]
    P = [k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return CameraCalibration(timestamp=stamp, frame_id=frame_id, width=k.width, height=k.height,
                             distortion_model="plumb_bob", D=[0.0] * 5, K=K,
                             R=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0], P=P)


def pipeline_annotations(output: PipelineOutput | None, stamp: Timestamp) -> ImageAnnotations:
    """The frame's detections (yellow, score), the confirmed tracks seen in it (grey,
    ``#id score``: the Re-ID classifier's) and the target (green, ``TARGET #id score``)."""
    boxes, labels, colours = [], [], []
    if output is not None:
        for detection in output.detections:
            boxes.append(detection.box)
            labels.append(f"{detection.score:.2f}")
            colours.append(DETECTION_COLOUR)
        for track, label, target in seen_tracks(output):
            boxes.append(track.box)
            labels.append(label)
            colours.append(TARGET_COLOUR if target else PERSON_COLOUR)
    return bag_foxglove.image_annotations(SDK_TYPES, stamp, np.reshape(boxes, (-1, 4)), labels, colours)
