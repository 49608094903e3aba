"""Re-ID training data: the crops of a rendered .npz and group-aware P x K batches.

A batch holds P identities with K crops each. Identities are drawn a look-alike group
at a time (a base and its look-alikes together), so most batches hold the hard
negatives the triplet loss needs. Reads the file written by ``sim.reid_data.dataset.save``
with numpy alone (no simulator import).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass
class Crops:
    """crops : (N, H, W, 3) uint8 RGB; labels : (N,) int 0..C-1; groups : (C,) int group of
    each identity."""

    crops: np.ndarray
    labels: np.ndarray
    groups: np.ndarray

    @property
    def classes(self) -> int:
        return len(self.groups)


def load_crops(*paths: str | Path) -> Crops:
    """Crops, labels and identity groups of one or more rendered data set files, joined:
    the identities of each file after those of the files before it (disjoint labels and
    groups; files rendered with different seeds hold different people)."""
    crops, labels, groups = [], [], []
    for path in paths:
        with np.load(Path(path)) as z:
            g = np.array([d["group"] for d in json.loads(str(z["identities"]))], dtype=np.int64)
            crops.append(z["crops"])
            labels.append(z["labels"].astype(np.int64) + sum(len(x) for x in groups))
            groups.append(g + sum(len(x) for x in groups))
    return Crops(np.concatenate(crops), np.concatenate(labels), np.concatenate(groups))


class GroupBatches:
    """Index batches of ``p`` identities x ``k`` crops, whole look-alike groups at a time.

    An identity with fewer than ``k`` crops repeats some; ``state``/``set_state`` expose
    the generator for resumable training.
    """

    def __init__(self, data: Crops, p: int, k: int, seed: int):
        self.p, self.k = p, k
        self._by_label = [np.flatnonzero(data.labels == c) for c in range(data.classes)]
        members: dict[int, list[int]] = {}
        for label, group in enumerate(data.groups):
            if len(self._by_label[label]):
                members.setdefault(int(group), []).append(label)
        self._groups = [np.array(m) for m in members.values()]
        self.rng = np.random.default_rng([seed, 0xBA7C])

    def next(self) -> np.ndarray:
        """(p * k,) crop indices, identity by identity."""
        chosen: list[int] = []
        for g in self.rng.permutation(len(self._groups)):
            for label in self._groups[g]:
                if len(chosen) < self.p:
                    chosen.append(int(label))
            if len(chosen) == self.p:
                break
        out = []
        for label in chosen:
            pool = self._by_label[label]
            out.append(self.rng.choice(pool, self.k, replace=len(pool) < self.k))
        return np.concatenate(out)

    def state(self) -> dict:
        return self.rng.bit_generator.state

    def set_state(self, state: dict) -> None:
        self.rng.bit_generator.state = state
