"""MP4 output and frame annotation shared by the simulator's videos and bag replays.

Images are (H, W, 3) uint8 RGB, drawn on in place; boxes [u_tl, v_tl, u_br, v_br] px.
"""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from mpf.pipeline import PipelineOutput
from mpf.tracker.track import Track


class Mp4Writer:
    """H.264 mp4 through the ffmpeg binary that imageio-ffmpeg ships; RGB frames of
    ``size`` (width, height) px, both even (yuv420p halves the colour planes). The video
    keeps that size: imageio would otherwise rescale sizes not divisible by its
    macro-block (a 160x90 camera came out 160x96, with a warning)."""

    def __init__(self, path: str | Path, fps: float, size: tuple[int, int]):
        import imageio_ffmpeg

        self._gen = imageio_ffmpeg.write_frames(
            str(path), size, fps=fps, codec="libx264", pix_fmt_in="rgb24",
            output_params=["-preset", "veryfast", "-crf", "23"], macro_block_size=2,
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


def seen_tracks(out: PipelineOutput) -> list[tuple[Track, str, bool]]:
    """The confirmed tracks seen in the frame, each with its label (``#id score``, the
    Re-ID classifier's score; ``TARGET #id score`` for the target) and whether it is the target."""
    scores = out.reid.scores if out.reid is not None else {}
    target_id = out.target.track_id if out.target is not None else None
    seen = []
    for track in out.tracks:
        if not track.confirmed or track.detection_index is None:
            continue
        score = scores.get(track.id)
        label = f"#{track.id}" + (f" {score:.2f}" if score is not None else "")
        target = track.id == target_id
        seen.append((track, "TARGET " + label if target else label, target))
    return seen


def draw_pipeline(image: np.ndarray, out: PipelineOutput) -> None:
    """The confirmed tracks seen in the frame (grey, ``#id score``) and the target
    (white, ``TARGET #id score``), in place."""
    for track, label, target in seen_tracks(out):
        if target:
            draw_box(image, track.box, (255, 255, 255), label, thickness=3)
        else:
            draw_box(image, track.box, (160, 160, 160), label, thickness=1)
