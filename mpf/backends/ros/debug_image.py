"""The debug overlay of the robot node: tracks, target and Re-ID state on the frame."""
from __future__ import annotations

import cv2
import numpy as np

from mpf.pipeline import PipelineOutput

TARGET_COLOUR = (255, 255, 255)
TRACK_COLOUR = (160, 160, 160)


def draw_debug(image: np.ndarray, out: PipelineOutput) -> np.ndarray:
    """A copy of (H, W, 3) uint8 RGB ``image`` with the confirmed tracks seen in the frame
    (``#id score``), the target (thick white, ``TARGET``) and the Re-ID state drawn."""
    canvas = np.ascontiguousarray(image).copy()
    scores = out.reid.scores if out.reid is not None else {}
    target_id = out.target.track_id if out.target is not None else None
    for track in out.tracks:
        if not track.confirmed or track.detection_index is None:
            continue
        score = scores.get(track.id)
        label = f"#{track.id}" + (f" {score:.2f}" if score is not None else "")
        is_target = track.id == target_id
        colour = TARGET_COLOUR if is_target else TRACK_COLOUR
        u0, v0, u1, v1 = (int(round(float(c))) for c in track.box)
        cv2.rectangle(canvas, (u0, v0), (u1 - 1, v1 - 1), colour, 3 if is_target else 1)
        cv2.putText(canvas, ("TARGET " if is_target else "") + label, (u0, max(v0 - 4, 12)),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv2.LINE_AA)
    state = out.reid.state.value if out.reid is not None else "-"
    text = f"{state}  v {out.command.v:+.2f} w {out.command.w:+.2f}"
    cv2.putText(canvas, text, (6, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 0), 1, cv2.LINE_AA)
    return canvas
