"""The debug overlay of the robot node: tracks, target and Re-ID state on the frame."""
from __future__ import annotations

import numpy as np

from mpf.pipeline import PipelineOutput
from mpf.video import draw_pipeline, draw_text


def draw_debug(image: np.ndarray, out: PipelineOutput) -> np.ndarray:
    """A copy of (H, W, 3) uint8 RGB ``image`` with the confirmed tracks seen in the frame
    (``#id score``), the target (thick white, ``TARGET``), the Re-ID state and the command."""
    canvas = np.ascontiguousarray(image).copy()
    draw_pipeline(canvas, out)
    state = out.reid.state.value if out.reid is not None else "-"
    draw_text(canvas, [f"{state}  v {out.command.v:+.2f} w {out.command.w:+.2f}"])
    return canvas
