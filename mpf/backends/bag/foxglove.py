"""Foxglove's ``foxglove_msgs/ImageAnnotations``, so Foxglove's image panel draws the
boxes of a recorded episode over its image.

The message definitions are Foxglove's public schemas (ImageAnnotations, PointsAnnotation,
TextAnnotation, CircleAnnotation, Point2, Color) written out as ROS .msg text; rosbags
renders ``builtin_interfaces/Time`` as ROS 1 ``time`` in ROS 1 bags. Boxes are pixel
corners [u_tl, v_tl, u_br, v_br] drawn as closed outlines with a label above them.
"""
from __future__ import annotations

import numpy as np

IMAGE_ANNOTATIONS = "foxglove_msgs/msg/ImageAnnotations"

DEFINITIONS = {
    "foxglove_msgs/msg/Color": "float64 r\nfloat64 g\nfloat64 b\nfloat64 a\n",
    "foxglove_msgs/msg/Point2": "float64 x\nfloat64 y\n",
    "foxglove_msgs/msg/CircleAnnotation": (
        "builtin_interfaces/Time timestamp\nfoxglove_msgs/Point2 position\nfloat64 diameter\n"
        "float64 thickness\nfoxglove_msgs/Color fill_color\nfoxglove_msgs/Color outline_color\n"),
    "foxglove_msgs/msg/PointsAnnotation": (
        "builtin_interfaces/Time timestamp\n"
        "uint8 UNKNOWN=0\nuint8 POINTS=1\nuint8 LINE_LOOP=2\nuint8 LINE_STRIP=3\nuint8 LINE_LIST=4\n"
        "uint8 type\nfoxglove_msgs/Point2[] points\nfoxglove_msgs/Color outline_color\n"
        "foxglove_msgs/Color[] outline_colors\nfoxglove_msgs/Color fill_color\nfloat64 thickness\n"),
    "foxglove_msgs/msg/TextAnnotation": (
        "builtin_interfaces/Time timestamp\nfoxglove_msgs/Point2 position\nstring text\n"
        "float64 font_size\nfoxglove_msgs/Color text_color\nfoxglove_msgs/Color background_color\n"),
    IMAGE_ANNOTATIONS: (
        "foxglove_msgs/CircleAnnotation[] circles\nfoxglove_msgs/PointsAnnotation[] points\n"
        "foxglove_msgs/TextAnnotation[] texts\n"),
}
LINE_LOOP = 2
THICKNESS = 2.0
"""Outline width (px)."""
FONT_SIZE = 12.0
"""Label height (px)."""
CLEAR = (0.0, 0.0, 0.0, 0.0)
LABEL_BACKGROUND = (0.0, 0.0, 0.0, 0.6)


def register(store) -> None:
    """Add the foxglove_msgs types to rosbags typestore ``store``."""
    from rosbags.typesys import get_types_from_msg

    types = {}
    for name, text in DEFINITIONS.items():
        types.update(get_types_from_msg(text, name))
    store.register(types)


def image_annotations(store, time, boxes: np.ndarray, labels: list[str], colours: list[tuple]):
    """ImageAnnotations of (N, 4) boxes [u_tl, v_tl, u_br, v_br] px, each a closed outline
    in its RGBA colour (components in [0, 1]) with its label above the top-left corner.
    ``time`` is a builtin_interfaces/Time of ``store`` (the image's stamp)."""
    t = store.types

    def colour(rgba):
        return t["foxglove_msgs/msg/Color"](*map(float, rgba))

    def point(u, v):
        return t["foxglove_msgs/msg/Point2"](x=float(u), y=float(v))

    outlines, texts = [], []
    for (u0, v0, u1, v1), label, rgba in zip(np.asarray(boxes, float).reshape(-1, 4), labels, colours, strict=True):
        outlines.append(t["foxglove_msgs/msg/PointsAnnotation"](
            timestamp=time, type=LINE_LOOP, points=[point(u0, v0), point(u1, v0), point(u1, v1), point(u0, v1)],
            outline_color=colour(rgba), outline_colors=[], fill_color=colour(CLEAR), thickness=THICKNESS))
        texts.append(t["foxglove_msgs/msg/TextAnnotation"](
            timestamp=time, position=point(u0, v0 - 2.0), text=label, font_size=FONT_SIZE,
            text_color=colour(rgba), background_color=colour(LABEL_BACKGROUND)))
    return t[IMAGE_ANNOTATIONS](circles=[], points=outlines, texts=texts)
