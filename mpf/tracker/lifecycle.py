"""Track confirmation and deletion rules."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class LifecycleConfig:
    """When a track counts as confirmed and when it is deleted."""

    confirm_after: int = field(default=2, metadata=dict(
        doc="a track is confirmed once it has had more than this many corrections "
            "(reference code: 2)", range=(0, None)))
    max_trace: float | None = field(default=7.0, metadata=dict(
        doc="delete a track when the trace of its state covariance exceeds this "
            "(reference code: 7.0; null disables)", range=(0.0, None)))
    max_coast_time: float | None = field(default=2.0, metadata=dict(
        doc="delete a track not updated for longer than this (null disables)", unit="s",
        range=(0.0, None)))


def is_confirmed(corrections: int, cfg: LifecycleConfig) -> bool:
    """Whether ``corrections`` Kalman corrections (detections after the first) confirm a track."""
    return corrections > cfg.confirm_after


def is_dead(trace: float, time_since_update: float, cfg: LifecycleConfig) -> bool:
    """Whether a track with state-covariance ``trace`` and ``time_since_update`` (s) is deleted."""
    if cfg.max_trace is not None and trace > cfg.max_trace:
        return True
    return cfg.max_coast_time is not None and time_since_update > cfg.max_coast_time
