"""CCF baseline classifier (Koide et al. 2020): online boosting over CCF channel maps.

``size`` N is the sample memory of CCF_<N>: the latest N/2 positives and N/2 negatives
are kept (N = 64 gives Koide's 32 + 32). N changes nothing else: the memory is only
used to train the weak classifiers that replace discarded ones; the boosting itself
learns each frame's samples online.

Koide's opposite-class banks (``monocular_person_following`` ``Context``): each class
keeps a bank of up to ``bank_size`` (32) samples, filled in arrival order and then
refreshed by replacing a random entry. Before each sample is learnt, one random sample
of the opposite class's bank is learnt again with its own label, so the boosting keeps
seeing both classes in frames where only the target is in view.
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
    bank_size: int = field(default=32, metadata=dict(
        doc="Koide's per-class feature bank: before each sample a random one of the opposite "
            "class's bank is learnt again (0 = off)", range=(0, None)))

    def __post_init__(self):
        if self.size % 2:
            raise ValueError(f"size N must be even (the memory keeps N/2 per class), got {self.size}")


class CcfClassifier:
    """Scores = boosting confidence in (-1, 1); samples are integral images of CCF maps.

    Each candidate's appearance is a (C, H, W) float or uint8 channel map; all maps
    must share one shape. ``update`` learns positives first, then negatives, one
    sample at a time, each after a replay from the opposite class's bank.
    """

    def __init__(self, cfg: CcfConfig, rng: np.random.Generator):
        self._cfg, self._rng = cfg, rng
        self._memory = {True: deque(maxlen=cfg.size // 2), False: deque(maxlen=cfg.size // 2)}
        self._banks: dict[bool, list[np.ndarray]] = {True: [], False: []}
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
                opposite = self._banks[not positive]
                if opposite:
                    self._learn(opposite[self._rng.integers(len(opposite))], not positive)
                self._bank(integral, positive)
                self._learn(integral, positive)

    def _bank(self, integral: np.ndarray, positive: bool) -> None:
        bank = self._banks[positive]
        if len(bank) < self._cfg.bank_size:
            bank.append(integral)
        elif bank:
            bank[self._rng.integers(len(bank))] = integral

    def _learn(self, integral: np.ndarray, positive: bool) -> None:
        self._memory[positive].append(integral)
        if self._boosting is None:
            self._boosting = OnlineBoosting(self._cfg.boosting, integral.shape[0], self._rng)
        memory = [(x, True) for x in self._memory[True]] + [(x, False) for x in self._memory[False]]
        self._boosting.update(integral, positive, memory)

    def score(self, features: np.ndarray) -> np.ndarray:
        """(K,) confidences in (-1, 1); 0 before the first update."""
        if self._boosting is None:
            return np.zeros(len(features))
        return self._boosting.confidence(features)
