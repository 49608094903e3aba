"""MP4 output: camera view with ground-truth boxes and a top-down inset of the scene."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

PALETTE = [(230, 25, 75), (60, 180, 75), (255, 225, 25), (0, 130, 200), (245, 130, 48),
           (145, 30, 180), (70, 240, 240), (240, 50, 230), (210, 245, 60), (250, 190, 212)]
"""RGB colours for person ids."""


def person_colour(index: int) -> tuple[int, int, int]:
    return PALETTE[index % len(PALETTE)]


class Mp4Writer:
    """H.264 mp4 through the ffmpeg binary that imageio-ffmpeg ships; RGB frames."""

    def __init__(self, path: str | Path, fps: float, size: tuple[int, int]):
        import imageio_ffmpeg

        self._gen = imageio_ffmpeg.write_frames(
            str(path), size, fps=fps, codec="libx264", pix_fmt_in="rgb24",
            output_params=["-preset", "veryfast", "-crf", "23"], macro_block_size=8,
            ffmpeg_log_level="error")
        self._gen.send(None)

    def write(self, rgb: np.ndarray) -> None:
        self._gen.send(np.ascontiguousarray(rgb))

    def close(self) -> None:
        self._gen.close()


def draw_box(image: np.ndarray, box: np.ndarray, colour, label: str, thickness: int = 2) -> None:
    """Draw a [u_tl, v_tl, u_br, v_br] box with a label above it, in place."""
    x1, y1, x2, y2 = (int(round(c)) for c in box)
    cv2.rectangle(image, (x1, y1), (x2 - 1, y2 - 1), colour, thickness)
    (tw, th), _ = cv2.getTextSize(label, cv2.FONT_HERSHEY_SIMPLEX, 0.45, 1)
    ty = max(y1 - 4, th + 2)
    cv2.rectangle(image, (x1, ty - th - 3), (x1 + tw + 4, ty + 2), colour, -1)
    cv2.putText(image, label, (x1 + 2, ty), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 1, cv2.LINE_AA)


def draw_text(image: np.ndarray, lines: list[str], origin=(6, 16)) -> None:
    """White text with a dark outline, one entry per line, in place."""
    x, y = origin
    for line in lines:
        cv2.putText(image, line, (x, y), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 3, cv2.LINE_AA)
        cv2.putText(image, line, (x, y), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1, cv2.LINE_AA)
        y += 16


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
