"""Short-term and long-term sample sets of one class (target or others) for GRR.

With N = ``size``:
- short-term set: FIFO of the latest N/2 samples;
- long-term set (when enabled): FIFO of ``long_term_factor`` * N samples (4N = 256 for
  N = 64) holding only *novel* samples;
- training set: a random draw of at most N/2 long-term samples followed by the
  short-term set in arrival order, so at most N samples.

Entry rule, as implemented. The "current training set" is the one the classifier was
last fitted on; its last ``novelty_reference`` (4) entries are the newest 4 short-term
samples before the current frame's samples are added. A new sample s is scored against
each of those references r_j (j = 1..R, R <= 4):

    novelty = w_cos * mean_j (1 - cos(desc_s, desc_rj))
            + w_h   * mean_j |h_s - h_rj|
            + w_a   * mean_j |a_s - a_rj|
            + w_d   * mean_j |d_s - d_rj|

with h, a, d the normalised height, aspect and distance cues of the sample vector and
(w_cos, w_h, w_a, w_d) = (0.3, 0.2, 0.3, 0.2). It enters the long-term set when
novelty > ``novelty_threshold`` (0.02); with no reference yet (first frame) it enters.
All samples of one frame are scored against the same (pre-frame) references.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np

from mpf.reid.sample_features import split_sample


@dataclass(frozen=True)
class SampleSetConfig:
    """Sizes and long-term entry rule of the GRR sample sets (per class)."""

    size: int = field(default=64, metadata=dict(
        doc="N: at most N training samples per class; the short-term set keeps N/2 (even)",
        range=(2, None)))
    long_term: bool = field(default=True, metadata=dict(
        doc="keep a long-term set of novel samples and replay up to N/2 of them (GRR_SLT); "
            "false = short-term only (GRR_ST)"))
    long_term_factor: int = field(default=4, metadata=dict(
        doc="long-term FIFO capacity in multiples of N", range=(1, None)))
    novelty_threshold: float = field(default=0.02, metadata=dict(
        doc="a sample enters the long-term set when its novelty score exceeds this",
        range=(0.0, None)))
    novelty_reference: int = field(default=4, metadata=dict(
        doc="number of newest training samples the novelty score compares against",
        range=(1, None)))
    novelty_weights: tuple[float, float, float, float] = field(default=(0.3, 0.2, 0.3, 0.2), metadata=dict(
        doc="novelty weights of (cosine distance, |d height|, |d aspect|, |d distance|)",
        range=(0.0, None)))
    draw_oldest_only: bool = field(default=False, metadata=dict(
        doc="draw replayed samples only from the oldest long-term entries (capacity - N/2, "
            "224 for N = 64), as the reference code does"))

    def __post_init__(self):
        if self.size % 2:
            raise ValueError(f"size N must be even (the short-term set keeps N/2), got {self.size}")

    @property
    def short_term_capacity(self) -> int:
        return self.size // 2

    @property
    def long_term_capacity(self) -> int:
        return self.long_term_factor * self.size


def novelty_scores(samples: np.ndarray, references: np.ndarray,
                   weights: tuple[float, float, float, float]) -> np.ndarray:
    """(n,) novelty of (n, D + 3) samples against (R, D + 3) references (R >= 1)."""
    desc_s, cues_s = split_sample(samples)
    desc_r, cues_r = split_sample(references)
    unit_s = desc_s / np.maximum(np.linalg.norm(desc_s, axis=1, keepdims=True), 1e-12)
    unit_r = desc_r / np.maximum(np.linalg.norm(desc_r, axis=1, keepdims=True), 1e-12)
    cosine_distance = (1.0 - unit_s @ unit_r.T).mean(axis=1)
    cue_distance = np.abs(cues_s[:, None, :] - cues_r[None, :, :]).mean(axis=1)
    return weights[0] * cosine_distance + cue_distance @ np.asarray(weights[1:])


class ClassSampleSet:
    """The short-term and long-term sets of one class; samples are (D + 3,) rows."""

    def __init__(self, cfg: SampleSetConfig):
        self._cfg = cfg
        self.short_term: deque[np.ndarray] = deque(maxlen=cfg.short_term_capacity)
        self.long_term: deque[np.ndarray] = deque(maxlen=cfg.long_term_capacity)

    def add(self, samples: np.ndarray) -> None:
        """Add one frame's (n, D + 3) samples of this class."""
        samples = np.asarray(samples, dtype=np.float64)
        if len(samples) == 0:
            return
        if self._cfg.long_term:
            recent = list(self.short_term)[-self._cfg.novelty_reference:]
            if recent:
                novel = novelty_scores(samples, np.stack(recent), self._cfg.novelty_weights) \
                    > self._cfg.novelty_threshold
            else:
                novel = np.ones(len(samples), dtype=bool)
            self.long_term.extend(samples[novel])
        self.short_term.extend(samples)

    def training_set(self, rng: np.random.Generator) -> np.ndarray:
        """(m, D + 3) training samples, m <= N: long-term draw then short-term set.

        Shape (0, 0) while the class has no samples yet.
        """
        rows = list(self.short_term)
        pool = list(self.long_term)
        if self._cfg.draw_oldest_only:
            pool = pool[:self._cfg.long_term_capacity - self._cfg.short_term_capacity]
        if pool:
            count = min(self._cfg.short_term_capacity, len(pool))
            picked = rng.choice(len(pool), size=count, replace=False)
            rows = [pool[i] for i in picked] + rows
        if not rows:
            return np.zeros((0, 0))
        return np.stack(rows)
