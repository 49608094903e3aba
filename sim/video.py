"""MP4 output: camera view with ground-truth boxes and a top-down inset of the scene."""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from mpf.video import Mp4Writer, draw_box, draw_text  # noqa: F401 - re-exported for sim modules

PALETTE = [(230, 25, 75), (60, 180, 75), (255, 225, 25), (0, 130, 200), (245, 130, 48),
           (145, 30, 180), (70, 240, 240), (240, 50, 230), (210, 245, 60), (250, 190, 212)]
"""RGB colours for person ids."""


def person_colour(index: int) -> tuple[int, int, int]:
    return PALETTE[index % len(PALETTE)]


@dataclass
class TopDown:
    """A square top-down map centred on the robot: ``metres`` across, ``size`` px."""

    obstacles: list[np.ndarray]
    size: int = 160
    metres: float = 10.0

    def draw(self, robot_xy: np.ndarray, robot_yaw: float, footprint: np.ndarray,
             people: list[tuple[np.ndarray, float, tuple[int, int, int], bool]]) -> np.ndarray:
        """(size, size, 3) RGB map; ``people`` rows are (xy, radius, colour, is_target)."""
        canvas = np.full((self.size, self.size, 3), 235, np.uint8)
        scale = self.size / self.metres
        centre = np.asarray(robot_xy, float)

        def px(points: np.ndarray) -> np.ndarray:
            rel = (np.atleast_2d(points) - centre) * scale
            return np.stack([self.size / 2 - rel[:, 1], self.size / 2 - rel[:, 0]], 1).round().astype(np.int32)

        for poly in self.obstacles:
            cv2.fillPoly(canvas, [px(poly)], (90, 90, 90))
        cv2.fillPoly(canvas, [px(footprint)], (40, 40, 40))
        heading = centre + 0.5 * np.array([np.cos(robot_yaw), np.sin(robot_yaw)])
        cv2.line(canvas, tuple(px(centre)[0]), tuple(px(heading)[0]), (255, 255, 255), 1)
        for xy, radius, colour, is_target in people:
            p = tuple(px(xy)[0])
            r = max(2, int(round(radius * scale)))
            cv2.circle(canvas, p, r, colour, -1)
            if is_target:
                cv2.circle(canvas, p, r + 3, (220, 0, 0), 1)
        cv2.rectangle(canvas, (0, 0), (self.size - 1, self.size - 1), (0, 0, 0), 1)
        return canvas


def inset(image: np.ndarray, panel: np.ndarray, margin: int = 6) -> None:
    """Paste ``panel`` into the top-right corner of ``image``, in place."""
    h, w = panel.shape[:2]
    image[margin:margin + h, -margin - w:-margin] = panel
