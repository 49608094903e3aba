"""The interface every online target classifier of the Re-ID state machine offers."""
from __future__ import annotations

from typing import Callable, Protocol, Sequence

import numpy as np

from mpf.reid.candidate import Candidate


class Classifier(Protocol):
    """An online binary classifier: target (positive) vs everyone else (negative).

    ``features`` turns one or more candidates into the classifier's sample array (first axis = one
    row per candidate); ``update`` learns from rows of it; ``score`` returns (K,) scores,
    higher = more target-like, on the classifier's own scale (the state machine's
    thresholds are configured per classifier).
    """

    def features(self, candidates: Sequence[Candidate], image_height: int) -> np.ndarray: ...

    def update(self, positives: np.ndarray, negatives: np.ndarray) -> None: ...

    def score(self, features: np.ndarray) -> np.ndarray: ...


ClassifierFactory = Callable[[np.random.Generator], Classifier]
"""Makes a fresh, untrained classifier drawing its randomness from the given Generator."""
