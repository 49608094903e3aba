"""The Foxglove image annotations a bag gets beside its box lists: for each detections
cloud (``topics.DETECTIONS``) and ground-truth boxes cloud (``topics.GT_BOXES``) written,
an ``ImageAnnotations`` of the same stamp on ``topics.DETECTION_ANNOTATIONS`` /
``topics.GT_BOX_ANNOTATIONS``: detections outlined in yellow with their score, people in
view in grey with their name, the target in green ("name (target)"). Names come from
the latched ``GT_PEOPLE_NAMES`` / ``GT_TARGET`` strings written before the boxes.
"""
from __future__ import annotations

import numpy as np

from mpf.backends import topics as T
from mpf.backends.bag import foxglove

DETECTION_COLOUR = (1.0, 0.85, 0.0, 1.0)
PERSON_COLOUR = (0.7, 0.7, 0.7, 1.0)
TARGET_COLOUR = (0.1, 0.9, 0.2, 1.0)


class BoxAnnotations:
    """``derived(topic, msg)``: the annotation messages a written message brings."""

    def __init__(self):
        self.names: list[str] = []
        self.target: str | None = None

    def derived(self, topic: str, msg, store) -> list[tuple[str, object]]:
        """(topic, ImageAnnotations of ``store``) for a box cloud, nothing for other
        messages or for a cloud whose rows do not unpack (it is written as given)."""
        try:
            return self._derived(topic, msg, store)
        except ValueError:
            return []

    def _derived(self, topic: str, msg, store) -> list[tuple[str, object]]:
        if topic == T.GT_PEOPLE_NAMES:
            self.names = msg.data.split(",")
        elif topic == T.GT_TARGET:
            self.target = msg.data
        elif topic == T.DETECTIONS:
            rows = T.unpack_rows(msg, T.DETECTION_FIELDS)
            labels = [f"{score:.2f}" for score in rows[:, 4]]
            return [(T.DETECTION_ANNOTATIONS, foxglove.image_annotations(
                store, msg.header.stamp, rows[:, :4], labels, [DETECTION_COLOUR] * len(rows)))]
        elif topic == T.GT_BOXES:
            rows = T.unpack_rows(msg, T.GT_BOX_FIELDS)
            rows = rows[np.any(rows[:, 1:5] != 0, axis=1)]  # people in view
            names = [self._name(int(i)) for i in rows[:, 0]]
            labels = [f"{n} (target)" if n == self.target else n for n in names]
            colours = [TARGET_COLOUR if n == self.target else PERSON_COLOUR for n in names]
            return [(T.GT_BOX_ANNOTATIONS, foxglove.image_annotations(store, msg.header.stamp, rows[:, 1:5],
                                                                      labels, colours))]
        return []

    def _name(self, index: int) -> str:
        return self.names[index] if 0 <= index < len(self.names) else f"person {index}"
