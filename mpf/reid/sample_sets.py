"""Short-term and long-term sample sets of one class (target or others) for GRR.

As the MPF reference code keeps them (``RRClassifier`` and ``RRClassifierWithStrategy``),
with N = ``size``:
- GRR_ST_N (no long-term set): a FIFO of the latest N samples; it is the training set.
- GRR_SLT_N: a short-term FIFO of the latest N/2 samples and a long-term FIFO of 4N
  (``long_term_factor`` N) samples that passed the entry rule below. Once the long-term
  set holds more than N/2 samples, the training set is a random draw, without
  replacement, of int((N - N/2) / (4N - N/2) * min(|LT|, 4N - N/2)) samples from its
  oldest 4N - N/2 entries (at most N/2: 32 of the oldest 224 for N = 64), followed by the
  short-term set; before that, the short-term set alone.

Entry rule. Samples are taken one at a time, in order; a sample s is scored against the
last R = ``novelty_reference`` (4) entries r_j of the class's training set (the replay
drawn after the previous frame, then the short-term set up to the sample before s, so
within one frame a sample is compared with the ones before it):

    novelty = w_cos * mean_j (1 - cos(desc_s, desc_rj))
            + w_h * |h_s - mean_j h_rj| + w_a * |a_s - mean_j a_rj| + w_d * |d_s - mean_j d_rj|

with h, a, d the height, aspect and distance cues of the sample and
(w_cos, w_h, w_a, w_d) = (0.3, 0.2, 0.3, 0.2). It enters the long-term set when
novelty > ``novelty_threshold`` (0.02). The class's very first sample has no reference
and does not enter. The training set is redrawn only when the class gets new samples.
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
        doc="N: at most N training samples per class (even)", range=(2, None)))
    long_term: bool = field(default=True, metadata=dict(
        doc="true (GRR_SLT): short-term FIFO of N/2 plus a replay of the long-term set; "
            "false (GRR_ST): a FIFO of the latest N"))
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

    def __post_init__(self):
        if self.size % 2:
            raise ValueError(f"size N must be even (the short-term set keeps N/2), got {self.size}")

    @property
    def short_term_capacity(self) -> int:
        return self.size // 2 if self.long_term else self.size

    @property
    def long_term_capacity(self) -> int:
        return self.long_term_factor * self.size

    @property
    def replay_pool(self) -> int:
        """How many of the oldest long-term entries the replay draws from (4N - N/2)."""
        return self.long_term_capacity - self.short_term_capacity


def novelty_scores(samples: np.ndarray, references: np.ndarray,
                   weights: tuple[float, float, float, float]) -> np.ndarray:
    """(n,) novelty of (n, D + 3) samples against (R, D + 3) references (R >= 1)."""
    desc_s, cues_s = split_sample(samples)
    desc_r, cues_r = split_sample(references)
    unit_s = desc_s / np.maximum(np.linalg.norm(desc_s, axis=1, keepdims=True), 1e-12)
    unit_r = desc_r / np.maximum(np.linalg.norm(desc_r, axis=1, keepdims=True), 1e-12)
    cosine_distance = (1.0 - unit_s @ unit_r.T).mean(axis=1)
    cue_distance = np.abs(cues_s - cues_r.mean(axis=0))
    return weights[0] * cosine_distance + cue_distance @ np.asarray(weights[1:])


class ClassSampleSet:
    """The short-term and long-term sets of one class; samples are (D + 3,) rows."""

    def __init__(self, cfg: SampleSetConfig, rng: np.random.Generator):
        self._cfg, self._rng = cfg, rng
        self.short_term: deque[np.ndarray] = deque(maxlen=cfg.short_term_capacity)
        self.long_term: deque[np.ndarray] = deque(maxlen=cfg.long_term_capacity)
        self._replay: list[np.ndarray] = []

    def add(self, samples: np.ndarray) -> None:
        """Add one frame's (n, D + 3) samples of this class, in order."""
        samples = np.asarray(samples, dtype=np.float64)
        if len(samples) == 0:
            return
        for sample in samples:
            if self._cfg.long_term and self.short_term:
                references = np.stack(self._training_rows()[-self._cfg.novelty_reference:])
                if novelty_scores(sample[None], references, self._cfg.novelty_weights)[0] \
                        > self._cfg.novelty_threshold:
                    self.long_term.append(sample)
            self.short_term.append(sample)
        self._replay = self._draw_replay()

    def _draw_replay(self) -> list[np.ndarray]:
        cfg = self._cfg
        if len(self.long_term) <= cfg.short_term_capacity:
            return []
        pool = list(self.long_term)[:cfg.replay_pool]
        count = int((cfg.size - cfg.short_term_capacity) / cfg.replay_pool * len(pool))
        picked = self._rng.choice(len(pool), size=count, replace=False)
        return [pool[i] for i in picked]

    def _training_rows(self) -> list[np.ndarray]:
        return self._replay + list(self.short_term)

    def training_set(self) -> np.ndarray:
        """(m, D + 3) training samples, m <= N: the long-term replay, then the short-term set.

        Shape (0, 0) while the class has no samples yet.
        """
        rows = self._training_rows()
        return np.stack(rows) if rows else np.zeros((0, 0))
