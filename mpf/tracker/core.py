"""The multi-person tracking loop shared by the width- and height-based trackers.

Per frame: predict every track to the frame stamp, drop overlapped boxes, turn the
remaining detections into processed measurements, gate and assign them to tracks,
correct the matched tracks, start tracks from the unmatched measurements the model
accepts, and delete tracks by the lifecycle rules. What differs between trackers (the
filter and the observation model) is injected as an ``ObservationModel``.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any, Protocol, Sequence

import numpy as np

from mpf.camera import CameraModel
from mpf.tracker.association import AssociationConfig, Innovation, admits, assign
from mpf.tracker.geometry import OverlapConfig, iou_matrix, overlap_keep
from mpf.tracker.lifecycle import LifecycleConfig, is_confirmed, is_dead
from mpf.tracker.track import Track
from mpf.types import Detection, Odometry, Pose2D


class TrackFilter(Protocol):
    """The state estimate of one track, in the odom frame."""

    def predict(self, dt: float) -> None:
        """Propagate the state by ``dt`` > 0 seconds."""

    def innovation(self, measurement: Any) -> Innovation:
        """Residual of ``measurement`` against the predicted observation, with its S."""

    def correct(self, measurement: Any) -> None:
        """Fuse ``measurement`` into the state."""

    def position(self) -> np.ndarray:
        """(2,) m."""

    def velocity(self) -> np.ndarray:
        """(2,) m/s."""

    def position_cov(self) -> np.ndarray:
        """(2, 2) m^2."""

    def trace(self) -> float:
        """Trace of the full state covariance."""

    def height(self) -> float | None:
        """Estimated neck height (m), or None when the state has none."""


class ObservationModel(Protocol):
    """Turns detections into measurements and starts filters from them."""

    def measure(self, detection: Detection, camera: CameraModel, pose: Pose2D,
                boxes: np.ndarray) -> Any | None:
        """The processed measurement of ``detection``, or None when it gives none;
        ``boxes`` (N, 4) are all of the frame's boxes, its own among them (people who may
        hide part of her)."""

    def start(self, detection: Detection, measurement: Any, camera: CameraModel,
              pose: Pose2D) -> TrackFilter | None:
        """A new filter from an unmatched measurement, or None when it may not start a track."""


@dataclass
class _Record:
    id: int
    filter: TrackFilter
    box: np.ndarray
    hits: int
    born: float
    last_update: float
    confirmed: bool = False
    detection_index: int | None = None


class Tracker:
    """Multi-person tracker in the odom frame; ``update`` once per camera frame."""

    def __init__(self, model: ObservationModel, overlap: OverlapConfig,
                 association: AssociationConfig, lifecycle: LifecycleConfig):
        self._model = model
        self._overlap = overlap
        self._association = association
        self._lifecycle = lifecycle
        self.reset()

    def reset(self) -> None:
        """Forget all tracks; ids restart at 1, as in a new tracker."""
        self._records: list[_Record] = []
        self._ids = itertools.count(1)
        self._stamp: float | None = None

    def update(self, detections: Sequence[Detection], camera: CameraModel,
               odom: Odometry, stamp: float) -> list[Track]:
        """Process one frame captured at ``stamp`` (s) with the robot at ``odom.pose``.

        Stamps must increase strictly. Returns every live track (confirmed or not),
        ordered by id.
        """
        previous = self._stamp
        if previous is not None:
            if not stamp > previous:
                raise ValueError(f"frame stamp {stamp} does not follow the previous {previous}")
            for rec in self._records:
                rec.filter.predict(stamp - previous)
        self._stamp = stamp
        pose = odom.pose

        boxes = np.array([d.box for d in detections], dtype=float).reshape(-1, 4)
        keep = overlap_keep(boxes, self._overlap)
        measured = []  # (detection index, processed measurement)
        for index in np.flatnonzero(keep):
            meas = self._model.measure(detections[index], camera, pose, boxes)
            if meas is not None:
                measured.append((int(index), meas))

        pairs = self._associate([m for _, m in measured])
        pairs += self._continue_boxes(pairs, detections, [i for i, _ in measured], previous)
        for rec in self._records:
            rec.detection_index = None
        matched = set()
        for row, col in pairs:
            rec, (index, meas) = self._records[row], measured[col]
            rec.filter.correct(meas)
            rec.box = np.array(detections[index].box, dtype=float)
            rec.hits += 1
            rec.last_update = stamp
            rec.detection_index = index
            rec.confirmed = rec.confirmed or is_confirmed(rec.hits - 1, self._lifecycle)
            matched.add(col)

        self._records = [r for r in self._records
                         if not is_dead(r.filter.trace(), stamp - r.last_update, self._lifecycle)]
        for col, (index, meas) in enumerate(measured):
            if col in matched:
                continue
            filt = self._model.start(detections[index], meas, camera, pose)
            if filt is None or is_dead(filt.trace(), 0.0, self._lifecycle):
                continue
            self._records.append(_Record(next(self._ids), filt,
                                         np.array(detections[index].box, dtype=float),
                                         hits=1, born=stamp, last_update=stamp,
                                         detection_index=index))
        return [self._snapshot(r, stamp) for r in self._records]

    def _associate(self, measurements: list[Any]) -> list[tuple[int, int]]:
        shape = (len(self._records), len(measurements))
        cost = np.zeros(shape)
        allowed = np.zeros(shape, dtype=bool)
        for row, rec in enumerate(self._records):
            for col, meas in enumerate(measurements):
                inn = rec.filter.innovation(meas)
                allowed[row, col] = admits(inn, self._association)
                if allowed[row, col]:
                    cost[row, col] = inn.cost()
        return assign(cost, allowed, self._association.method)

    def _continue_boxes(self, pairs: list[tuple[int, int]], detections: Sequence[Detection],
                        measured: list[int], previous: float | None) -> list[tuple[int, int]]:
        """(track row, measurement column) pairs of the box continuation stage
        (``AssociationConfig.continuation_iou``): tracks matched in the previous frame and
        not in ``pairs``, against the measurements left over (``measured``: the detection
        index of each column), by IoU of the boxes."""
        threshold = self._association.continuation_iou
        if threshold is None or previous is None:
            return []
        taken_rows, taken_cols = {row for row, _ in pairs}, {col for _, col in pairs}
        rows = [r for r, rec in enumerate(self._records) if rec.last_update == previous and r not in taken_rows]
        cols = [c for c in range(len(measured)) if c not in taken_cols]
        if not rows or not cols:
            return []
        iou = iou_matrix(np.array([self._records[r].box for r in rows]),
                         np.array([detections[measured[c]].box for c in cols], dtype=float))
        chosen = assign(1.0 - iou, iou >= threshold, "gnn")
        return [(rows[r], cols[c]) for r, c in chosen]

    @staticmethod
    def _snapshot(rec: _Record, stamp: float) -> Track:
        f = rec.filter
        return Track(id=rec.id, position=f.position().copy(), velocity=f.velocity().copy(),
                     cov=f.position_cov().copy(), box=rec.box.copy(), hits=rec.hits,
                     confirmed=rec.confirmed, born=rec.born, last_update=rec.last_update,
                     age=stamp - rec.born, time_since_update=stamp - rec.last_update,
                     detection_index=rec.detection_index, height=f.height())
