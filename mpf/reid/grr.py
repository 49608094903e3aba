"""GRR: the paper's target classifier, ridge regression over short/long-term sample sets."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from mpf.reid.candidate import Candidate
from mpf.reid.ridge import RidgeConfig, RidgeRegressor
from mpf.reid.sample_features import sample_features
from mpf.reid.sample_sets import ClassSampleSet, SampleSetConfig


@dataclass(frozen=True)
class GrrConfig:
    """Global-descriptor ridge regression classifier (GRR_ST_<N> / GRR_SLT_<N>)."""

    ridge: RidgeConfig = field(default_factory=RidgeConfig, metadata=dict(
        doc="ridge regression settings"))
    samples: SampleSetConfig = field(default_factory=SampleSetConfig, metadata=dict(
        doc="per-class sample sets"))


class GrrClassifier:
    """Target score = ridge regression output for labels 1 (target) / 0 (others).

    Every ``update`` adds the frame's samples to the per-class sample sets, draws a
    training set (at most N per class) and refits the ridge model from scratch.
    Samples are (D + 3,) rows from ``mpf.reid.sample_features``.
    """

    def __init__(self, cfg: GrrConfig, rng: np.random.Generator):
        self._rng = rng
        self._model = RidgeRegressor(cfg.ridge)
        self.positives = ClassSampleSet(cfg.samples)
        self.negatives = ClassSampleSet(cfg.samples)

    def features(self, candidates: Sequence[Candidate], image_height: int) -> np.ndarray:
        """(K, D + 3) samples of the candidates."""
        return sample_features(candidates, image_height)

    def update(self, positives: np.ndarray, negatives: np.ndarray) -> None:
        """Learn from (P, D + 3) target samples and (Q, D + 3) other samples of one frame."""
        self.positives.add(positives)
        self.negatives.add(negatives)
        pos = self.positives.training_set(self._rng)
        neg = self.negatives.training_set(self._rng)
        parts = [p for p in (pos, neg) if len(p)]
        if not parts:
            raise ValueError("GRR update without any sample")
        self._model.fit(np.concatenate(parts), np.concatenate([np.ones(len(pos)), np.zeros(len(neg))]))

    def score(self, features: np.ndarray) -> np.ndarray:
        """(K,) raw regression outputs (about 1 = target, 0 = others)."""
        return self._model.predict(features)
