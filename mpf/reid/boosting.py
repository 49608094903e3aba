"""Online boosting for feature selection (Grabner and Bischof 2006) over CCF weak classifiers.

S selectors each own M weak classifiers (a random channel and rectangle of the CCF map,
a Gaussian naive Bayes on the rectangle mean). A training sample passes through the
selectors in order with importance lambda (1 at the start): in selector n every weak
classifier learns the sample with weight lambda, its weighted error
e = lambda_wrong / (lambda_correct + lambda_wrong) is updated (both start at 1), the
lowest-error one becomes the selector's choice with vote alpha = 0.5 ln((1 - e) / e),
and lambda is multiplied by 1 / (2 (1 - e)) if that choice was right, 1 / (2 e) if
wrong. Then, with probability ``replace_probability``, the selector's worst weak
classifier (the highest error apart from the chosen one) is replaced by a new random
one trained on the sample memory (the latest positives and negatives). A selector whose
best error exceeds 0.5 is disabled (no vote), its worst weak classifier is replaced and
the sample goes no further, as in Koide's implementation.

Confidence = 2 sigmoid(gain * sum_n alpha_n h_n(x) / U) - 1 in (-1, 1), with
U = S * 0.5 ln((1 - e_U) / e_U) the total vote at error e_U (0.05) per selector.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from mpf.reid.ccf_features import box_means, pixel_bounds, random_rectangles, rectangle_means
from mpf.reid.naive_bayes import GaussianNaiveBayes


@dataclass(frozen=True)
class BoostingConfig:
    """Online boosting of CCF rectangle-mean weak classifiers (Koide's values)."""

    selectors: int = field(default=15, metadata=dict(doc="number of selectors", range=(1, None)))
    weak_per_selector: int = field(default=15, metadata=dict(
        doc="weak classifiers owned by each selector", range=(2, None)))
    min_side: float = field(default=0.2, metadata=dict(
        doc="smallest rectangle side as a fraction of the map side", range=(0.01, 1.0)))
    max_side: float = field(default=0.5, metadata=dict(
        doc="largest rectangle side as a fraction of the map side", range=(0.01, 1.0)))
    replace_probability: float = field(default=0.5, metadata=dict(
        doc="chance per selector and training sample that its worst weak classifier is replaced",
        range=(0.0, 1.0)))
    confidence_gain: float = field(default=3.0, metadata=dict(
        doc="sigmoid gain of the confidence", range=(0.0, None)))
    confidence_error: float = field(default=0.05, metadata=dict(
        doc="per-selector error whose vote, times the selector count, normalises the confidence",
        range=(1e-6, 0.5)))

    def __post_init__(self):
        if self.min_side > self.max_side:
            raise ValueError(f"min_side {self.min_side} exceeds max_side {self.max_side}")
        if not self.confidence_error < 0.5:
            raise ValueError(f"confidence_error must be < 0.5, got {self.confidence_error}")


Memory = Sequence[tuple[np.ndarray, bool]]
"""Samples a new weak classifier is trained on: (integral image (C, H+1, W+1), positive)."""


class OnlineBoosting:
    """Strong classifier over (C, H + 1, W + 1) integral images of CCF maps."""

    def __init__(self, cfg: BoostingConfig, channels: int, rng: np.random.Generator):
        self._cfg, self._rng, self._n_channels = cfg, rng, channels
        shape = (cfg.selectors, cfg.weak_per_selector)
        self.channels = rng.integers(0, channels, size=shape)
        self.rects = random_rectangles(rng, cfg.selectors * cfg.weak_per_selector,
                                       cfg.min_side, cfg.max_side).reshape(shape + (4,))
        self.bayes = GaussianNaiveBayes(shape)
        self.correct = np.ones(shape)
        self.wrong = np.ones(shape)
        self.best = np.full(cfg.selectors, -1)
        self.alpha = np.zeros(cfg.selectors)

    def update(self, integral: np.ndarray, positive: bool, memory: Memory) -> None:
        """Learn one (C, H + 1, W + 1) sample.

        ``memory`` (non-empty, normally including this sample) trains replacement weak
        classifiers, positives first, each class oldest first.
        """
        cfg = self._cfg
        label = 1.0 if positive else -1.0
        values = rectangle_means(integral[None], self.channels.ravel(),
                                 self.rects.reshape(-1, 4)).reshape(self.channels.shape)
        importance = 1.0
        for n in range(cfg.selectors):
            self.bayes.update(n, values[n], positive, importance)
            right = self.bayes.predict(n, values[n]) == label
            self.correct[n] += importance * right
            self.wrong[n] += importance * ~right
            errors = self.wrong[n] / (self.correct[n] + self.wrong[n])
            best = int(np.argmin(errors))
            worst = int(np.argmax(np.where(np.arange(len(errors)) == best, -np.inf, errors)))
            error = float(errors[best])
            if error > 0.5:
                self.best[n], self.alpha[n] = -1, 0.0
                self._replace(n, worst, memory)
                return
            self.best[n], self.alpha[n] = best, 0.5 * math.log((1.0 - error) / error)
            importance /= 2.0 * (1.0 - error) if right[best] else 2.0 * error
            if self._rng.random() < cfg.replace_probability:
                self._replace(n, worst, memory)

    def _replace(self, n: int, m: int, memory: Memory) -> None:
        self.channels[n, m] = self._rng.integers(0, self._n_channels)
        self.rects[n, m] = random_rectangles(self._rng, 1, self._cfg.min_side, self._cfg.max_side)[0]
        self.correct[n, m] = self.wrong[n, m] = 1.0
        channel = int(self.channels[n, m])
        shape = memory[0][0].shape
        x0, y0, x1, y1 = (int(b) for b in pixel_bounds(self.rects[n, m], shape[1] - 1, shape[2] - 1)[0])
        values = [float(box_means(integral, channel, x0, y0, x1, y1)) for integral, _ in memory]
        positives = [positive for _, positive in memory]
        self.bayes.refit((n, m), values, positives)

    def confidence(self, integrals: np.ndarray) -> np.ndarray:
        """(K,) confidences in (-1, 1) of (K, C, H + 1, W + 1) integral images (0 untrained)."""
        cfg = self._cfg
        active = np.flatnonzero(self.best >= 0)
        votes = np.zeros(len(integrals))
        if len(active):
            chosen = self.best[active]
            values = rectangle_means(integrals, self.channels[active, chosen], self.rects[active, chosen])
            votes = self.bayes.predict((active, chosen), values) @ self.alpha[active]
        bound = cfg.selectors * 0.5 * math.log((1.0 - cfg.confidence_error) / cfg.confidence_error)
        return 2.0 / (1.0 + np.exp(-cfg.confidence_gain * votes / bound)) - 1.0
