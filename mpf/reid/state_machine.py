"""The Re-ID state machine: INITIAL -> INITIAL_TRAINING -> TRACKING <-> REID.

Per frame it receives the confirmed tracks as candidates and
- INITIAL: picks the initial target (``initial_target``) and starts a new classifier;
- INITIAL_TRAINING: updates the classifier (positive = target, negatives = all other
  candidates) for ``initial_training_frames`` frames in which the target is present;
  losing the target here goes back to INITIAL;
- TRACKING: scores every candidate; the target's track lost or its score below
  ``switch_threshold`` -> REID; otherwise, when the score is >= ``update_threshold``,
  updates the classifier as above;
- REID: scores every candidate; one scoring >= ``id_threshold`` in ``id_frames``
  consecutive frames (absent or below -> its count restarts) becomes the target
  (the best-scoring one if several qualify at once) -> TRACKING. The classifier is not
  updated in REID. ``id_count = "cumulative"`` reproduces the MPF reference code,
  whose counts never restart.
A transition takes effect from the next frame (the frame that triggers REID does not
count towards re-identification).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Literal, Sequence

import numpy as np

from mpf.reid.candidate import Candidate
from mpf.reid.classifier import Classifier, ClassifierFactory
from mpf.reid.initial_target import InitialTargetConfig, pick_initial_target


@dataclass(frozen=True)
class StateMachineConfig:
    """Thresholds and frame counts of the Re-ID logic (defaults: the paper's)."""

    initial: InitialTargetConfig = field(default_factory=InitialTargetConfig, metadata=dict(
        doc="initial target choice"))
    initial_training_frames: int = field(default=5, metadata=dict(
        doc="frames of classifier updates before tracking starts", range=(1, None)))
    switch_threshold: float = field(default=0.35, metadata=dict(
        doc="delta_switch: a target score below this starts Re-ID"))
    update_threshold: float = field(default=0.35, metadata=dict(
        doc="the classifier learns a tracking frame only when the target scores at least this"))
    id_threshold: float = field(default=0.60, metadata=dict(
        doc="delta_id: Re-ID score a candidate must reach"))
    id_frames: int = field(default=5, metadata=dict(
        doc="N_id: frames at or above delta_id that re-identify a candidate", range=(1, None)))
    id_count: Literal["consecutive", "cumulative"] = field(default="consecutive", metadata=dict(
        doc="consecutive (paper) or cumulative, never reset (MPF reference code's defect)"))

    def __post_init__(self):
        if self.update_threshold < self.switch_threshold:
            raise ValueError(f"update_threshold {self.update_threshold} is below "
                             f"switch_threshold {self.switch_threshold}")


class ReidState(str, Enum):
    INITIAL = "INITIAL"
    INITIAL_TRAINING = "INITIAL_TRAINING"
    TRACKING = "TRACKING"
    REID = "REID"


@dataclass(frozen=True)
class ReidOutput:
    """Result of one frame.

    state        : the state after this frame.
    target_id    : track id of the target, None unless INITIAL_TRAINING or TRACKING.
    target_score : the target's score this frame (None without a scored target).
    scores       : classifier score per candidate track id (empty in INITIAL).
    """

    state: ReidState
    target_id: int | None
    target_score: float | None
    scores: dict[int, float]


class ReidStateMachine:
    """Tracks which candidate is the target, learning its appearance online."""

    def __init__(self, cfg: StateMachineConfig, classifier_factory: ClassifierFactory,
                 rng: np.random.Generator):
        self._cfg, self._factory, self._rng = cfg, classifier_factory, rng
        self.state = ReidState.INITIAL
        self.target_id: int | None = None
        self.classifier: Classifier | None = None
        self._trained_frames = 0
        self._streaks: dict[int, int] = {}

    def step(self, candidates: Sequence[Candidate], image_height: int) -> ReidOutput:
        """Process one frame's confirmed tracks; ``image_height`` in pixels."""
        ids = [c.track_id for c in candidates]
        if len(set(ids)) != len(ids):
            raise ValueError(f"duplicate track ids among candidates: {ids}")
        if self.state is ReidState.INITIAL:
            target = pick_initial_target(candidates, self._cfg.initial)
            if target is None:
                return ReidOutput(self.state, None, None, {})
            self.classifier = self._factory(self._rng)
            self.state, self.target_id, self._trained_frames = ReidState.INITIAL_TRAINING, target.track_id, 0
        if self.state is ReidState.INITIAL_TRAINING:
            return self._initial_training(candidates, ids, image_height)
        if self.state is ReidState.TRACKING:
            return self._tracking(candidates, ids, image_height)
        return self._reid(candidates, ids, image_height)

    def _initial_training(self, candidates, ids, image_height) -> ReidOutput:
        if self.target_id not in ids:
            self.state, self.target_id, self.classifier = ReidState.INITIAL, None, None
            return ReidOutput(self.state, None, None, {})
        features = self.classifier.features(candidates, image_height)
        self._learn(features, ids.index(self.target_id))
        self._trained_frames += 1
        scores = self.classifier.score(features)
        if self._trained_frames >= self._cfg.initial_training_frames:
            self.state = ReidState.TRACKING
        return self._output(ids, scores, self.target_id)

    def _tracking(self, candidates, ids, image_height) -> ReidOutput:
        features, scores = self._score(candidates, image_height)
        if self.target_id not in ids:
            return self._lose_target(ids, scores)
        index = ids.index(self.target_id)
        if scores[index] < self._cfg.switch_threshold:
            return self._lose_target(ids, scores)
        if scores[index] >= self._cfg.update_threshold:
            self._learn(features, index)
        return self._output(ids, scores, self.target_id)

    def _reid(self, candidates, ids, image_height) -> ReidOutput:
        _, scores = self._score(candidates, image_height)
        consecutive = self._cfg.id_count == "consecutive"
        if consecutive:
            self._streaks = {i: n for i, n in self._streaks.items() if i in ids}
        for track_id, score in zip(ids, scores):
            if score >= self._cfg.id_threshold:
                self._streaks[track_id] = self._streaks.get(track_id, 0) + 1
            elif consecutive:
                self._streaks.pop(track_id, None)
        found = [k for k, i in enumerate(ids) if self._streaks.get(i, 0) >= self._cfg.id_frames]
        if not found:
            return self._output(ids, scores, None)
        best = max(found, key=lambda k: scores[k])
        self.state, self.target_id = ReidState.TRACKING, ids[best]
        self._streaks.clear()
        return self._output(ids, scores, self.target_id)

    def _score(self, candidates, image_height) -> tuple[np.ndarray | None, np.ndarray]:
        if not candidates:
            return None, np.zeros(0)
        features = self.classifier.features(candidates, image_height)
        return features, self.classifier.score(features)

    def _learn(self, features: np.ndarray, index: int) -> None:
        others = np.arange(len(features)) != index
        self.classifier.update(features[index:index + 1], features[others])

    def _lose_target(self, ids, scores) -> ReidOutput:
        self.state, self.target_id = ReidState.REID, None
        self._streaks.clear()
        return self._output(ids, scores, None)

    def _output(self, ids, scores, target_id) -> ReidOutput:
        by_id = {i: float(s) for i, s in zip(ids, scores)}
        return ReidOutput(self.state, target_id, by_id.get(target_id), by_id)
