"""Incremental Gaussian naive Bayes on scalar features, for an array of weak classifiers.

Each weak classifier keeps, per class, a Gaussian of its scalar feature estimated
online with the Kalman-style estimator of Grabner and Bischof ("On-line boosting and
vision", 2006) as Koide's baseline does: gain K = min(1 - 1e-6, w P / (P + R)),
mean <- K f + (1 - K) mean, var <- K (f - mean)^2 + (1 - K) var, P <- (1 - K) P, plus
the accumulated sample weight as the class prior. It predicts +1 (target) when
prior_pos N(f; pos) > prior_neg N(f; neg), else -1 (compared in log space).
"""
from __future__ import annotations

import math

import numpy as np

MEASUREMENT_NOISE = 0.01
"""R of the estimator (Koide's value)."""

INITIAL_P = 1000.0
"""Initial estimate variance P (Koide's value)."""

INITIAL_MEAN, INITIAL_VAR = 0.0, 1.0
"""Gaussian before any sample (Koide's values)."""

INITIAL_PRIOR = 1e-6
"""Accumulated weight of a class before any sample (Koide's value)."""

MAX_GAIN = 1.0 - 1e-6
VAR_FLOOR = 1e-12

NEG, POS = 0, 1
"""Class index along the last axis of the state arrays."""


def kalman_step(mean, var, p, value, weight):
    """One estimator step on floats or arrays; returns the new (mean, var, p)."""
    gain = np.minimum(MAX_GAIN, weight * p / (p + MEASUREMENT_NOISE))
    new_mean = gain * value + (1.0 - gain) * mean
    return new_mean, gain * (value - new_mean) ** 2 + (1.0 - gain) * var, (1.0 - gain) * p


def _with_class(index, cls: int) -> tuple:
    """Index into a state array: leading weak-classifier selection, then the class."""
    return (index if isinstance(index, tuple) else (index,)) + (Ellipsis, cls)


class GaussianNaiveBayes:
    """State arrays of shape ``shape + (2,)`` (last axis: NEG, POS)."""

    def __init__(self, shape: tuple[int, ...]):
        full = tuple(shape) + (2,)
        self.mean = np.full(full, INITIAL_MEAN)
        self.var = np.full(full, INITIAL_VAR)
        self.p = np.full(full, INITIAL_P)
        self.prior = np.full(full, INITIAL_PRIOR)

    def update(self, index, values: np.ndarray, positive: bool, weight: float) -> None:
        """Add feature ``values`` (shape of the selection ``index``) of one sample."""
        c = _with_class(index, POS if positive else NEG)
        self.mean[c], self.var[c], self.p[c] = kalman_step(
            self.mean[c], self.var[c], self.p[c], values, weight)
        self.prior[c] += weight

    def refit(self, index: tuple[int, ...], values: list[float], positives: list[bool]) -> None:
        """Reset the single weak classifier at ``index`` and train it on a sample sequence
        (unit weights, in order)."""
        state = {cls: (INITIAL_MEAN, INITIAL_VAR, INITIAL_P) for cls in (NEG, POS)}
        counts = {NEG: 0, POS: 0}
        for value, positive in zip(values, positives):
            cls = POS if positive else NEG
            state[cls] = kalman_step(*state[cls], value, 1.0)
            counts[cls] += 1
        for cls, (mean, var, p) in state.items():
            c = _with_class(index, cls)
            self.mean[c], self.var[c], self.p[c] = mean, var, p
            self.prior[c] = INITIAL_PRIOR + counts[cls]

    def predict(self, index, values: np.ndarray) -> np.ndarray:
        """+1 / -1 predictions for ``values`` whose trailing axes match the selection ``index``."""
        log_post = []
        for cls in (NEG, POS):
            c = _with_class(index, cls)
            var = np.maximum(self.var[c], VAR_FLOOR)
            log_post.append(np.log(self.prior[c]) - 0.5 * np.log(2.0 * math.pi * var)
                            - (values - self.mean[c]) ** 2 / (2.0 * var))
        return np.where(log_post[1] > log_post[0], 1.0, -1.0)
