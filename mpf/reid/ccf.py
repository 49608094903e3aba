"""CCF baseline classifier (Koide et al. 2020): online boosting over CCF channel maps.

``size`` N is the sample memory of CCF_<N>: the latest N/2 positives and N/2 negatives
are kept (N = 64 gives Koide's 32 + 32). N changes nothing else: the memory is only
used to train the weak classifiers that replace discarded ones; the boosting itself
learns each frame's samples online.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from mpf.reid.boosting import BoostingConfig, OnlineBoosting
from mpf.reid.candidate import Candidate
from mpf.reid.ccf_features import integral_images


@dataclass(frozen=True)
class CcfConfig:
    """CCF + online boosting classifier (CCF_<N>)."""

    size: int = field(default=64, metadata=dict(
        doc="N: the latest N/2 samples per class train replacement weak classifiers (even)",
        range=(2, None)))
    boosting: BoostingConfig = field(default_factory=BoostingConfig, metadata=dict(
        doc="online boosting settings"))

    def __post_init__(self):
        if self.size % 2:
            raise ValueError(f"size N must be even (the memory keeps N/2 per class), got {self.size}")


class CcfClassifier:
    """Scores = boosting confidence in (-1, 1); samples are integral images of CCF maps.

    Each candidate's appearance is a (C, H, W) float or uint8 channel map; all maps
    must share one shape. ``update`` learns positives first, then negatives, one
    sample at a time.
    """

    def __init__(self, cfg: CcfConfig, rng: np.random.Generator):
        self._cfg, self._rng = cfg, rng
        self._positives: deque[np.ndarray] = deque(maxlen=cfg.size // 2)
        self._negatives: deque[np.ndarray] = deque(maxlen=cfg.size // 2)
        self._boosting: OnlineBoosting | None = None

    def features(self, candidates: Sequence[Candidate], image_height: int) -> np.ndarray:
        """(K, C, H + 1, W + 1) integral images of K >= 1 candidates' channel maps."""
        maps = [np.asarray(c.appearance) for c in candidates]
        if not maps or any(m.ndim != 3 for m in maps) or len({m.shape for m in maps}) > 1:
            raise ValueError("CCF needs one or more (C, H, W) channel maps of one shape, got "
                             + (", ".join(str(m.shape) for m in maps) or "none"))
        return integral_images(np.stack(maps))

    def update(self, positives: np.ndarray, negatives: np.ndarray) -> None:
        """Learn (P, C, H + 1, W + 1) target and (Q, ...) other integral images."""
        for samples, positive in ((positives, True), (negatives, False)):
            for integral in samples:
                (self._positives if positive else self._negatives).append(integral)
                if self._boosting is None:
                    self._boosting = OnlineBoosting(self._cfg.boosting, integral.shape[0], self._rng)
                memory = [(x, True) for x in self._positives] + [(x, False) for x in self._negatives]
                self._boosting.update(integral, positive, memory)

    def score(self, features: np.ndarray) -> np.ndarray:
        """(K,) confidences in (-1, 1); 0 before the first update."""
        if self._boosting is None:
            return np.zeros(len(features))
        return self._boosting.confidence(features)
