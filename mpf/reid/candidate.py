"""What the Re-ID stage receives per confirmed track in one frame."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Candidate:
    """One confirmed track in the current frame, as the Re-ID stage sees it.

    track_id   : the tracker's id, stable while the track lives.
    box        : (4,) float, [u_tl, v_tl, u_br, v_br] pixels.
    position   : (2,) float, (x, y) of the person in base_link (m).
    appearance : the classifier's input computed from the box crop elsewhere: a (D,)
                 float32 L2-normalised global descriptor for GRR, or a (C, H, W) float
                 or uint8 CCF channel map for the CCF baseline.
    """

    track_id: int
    box: np.ndarray
    position: np.ndarray
    appearance: np.ndarray

    @property
    def distance(self) -> float:
        """Planar distance from base_link to the person (m)."""
        return math.hypot(float(self.position[0]), float(self.position[1]))
