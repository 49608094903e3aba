"""GRR: the paper's target classifier, ridge regression over short/long-term sample sets."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from mpf.reid.candidate import Candidate
from mpf.reid.ridge import RidgeConfig, RidgeRegressor
from mpf.reid.sample_features import sample_features, split_sample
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

    Samples are (D + 3,) rows from ``mpf.reid.sample_features``: the descriptor and three
    tracking cues. As in the reference code, the regression is fitted and queried on the
    descriptor alone; the cues only decide which samples enter the long-term sets.
    Every ``update`` adds the frame's samples to the per-class sample sets and refits
    the ridge model from scratch on their training sets (at most N per class).
    """

    def __init__(self, cfg: GrrConfig, rng: np.random.Generator):
        self._model = RidgeRegressor(cfg.ridge)
        self.positives = ClassSampleSet(cfg.samples, rng)
        self.negatives = ClassSampleSet(cfg.samples, rng)

    def features(self, candidates: Sequence[Candidate], image_height: int) -> np.ndarray:
        """(K, D + 3) samples of the candidates."""
        return sample_features(candidates, image_height)

    def update(self, positives: np.ndarray, negatives: np.ndarray) -> None:
        """Learn from (P, D + 3) target samples and (Q, D + 3) other samples of one frame."""
        self.positives.add(positives)
        self.negatives.add(negatives)
        pos = self.positives.training_set()
        neg = self.negatives.training_set()
        parts = [split_sample(p)[0] for p in (pos, neg) if len(p)]
        if not parts:
            raise ValueError("GRR update without any sample")
        self._model.fit(np.concatenate(parts), np.concatenate([np.ones(len(pos)), np.zeros(len(neg))]))

    def score(self, features: np.ndarray) -> np.ndarray:
        """(K,) raw regression outputs of (K, D + 3) samples' descriptors (about 1 = target)."""
        return self._model.predict(split_sample(features)[0])
