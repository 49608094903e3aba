"""Scoring the pipeline against ground truth, frame by frame.

The pipeline's target is identified with the person whose visible box overlaps the
target track's box most (IoU >= 0.3); the target counts as visible in a frame when the
simulated detector could find it at all (``sim.detector.model.detectable``: unoccluded
enough and tall enough), misses and noise aside.

Everything here is a function of sim time and seeded draws, except the stage timings
(``StageTiming``, ``timing_row``), which are wall clock and go to timing.csv and
timing.json, never to frames.csv or metrics.json.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from mpf.evaluation.identity import identify as identify_box
from mpf.evaluation.precision import centre
from mpf.pipeline import STAGES, PipelineOutput
from mpf.tracker.geometry import odom_to_base
from mpf.types import Pose2D
from sim.detector import DetectorNoise
from sim.detector.config import px_scale
from sim.detector.model import detectable
from sim.groundtruth import PersonView


def identify(box: np.ndarray | None, views: tuple[PersonView, ...]) -> int | None:
    """Index of the person whose visible box best overlaps ``box`` (mpf.evaluation.identity)."""
    return identify_box(box, [v.box for v in views])


@dataclass
class PipelineMetrics:
    """Accumulates per delivered frame; ``summary()`` gives the metrics.json keys (no
    wall-clock figure: those are ``StageTiming``'s)."""

    target_index: int
    detector: DetectorNoise
    image_height: int
    visible_frames: int = 0
    correct_frames: int = 0
    wrong_person_seconds: float = 0.0
    target_lost_seconds: float = 0.0
    id_switches: int = 0
    skipped_frames: int = 0
    rejected_detections: int = 0
    centre_errors: list[float] = field(default_factory=list)
    distance_errors: list[float] = field(default_factory=list)
    _last_identity: int | None = None
    _last_stamp: float | None = None

    def on_frame(self, out: PipelineOutput, views: tuple[PersonView, ...], odom_pose: Pose2D,
                 robot_pose: Pose2D, people_xy: np.ndarray, frame_period: float) -> int | None:
        """Score one frame; returns the person the pipeline's target is (or None)."""
        dt = frame_period if self._last_stamp is None else out.stamp - self._last_stamp
        self._last_stamp = out.stamp
        self.skipped_frames += int(out.skipped is not None)
        self.rejected_detections += out.rejected_detections
        truth = views[self.target_index]
        visible = detectable(truth, self.detector, px_scale(self.image_height))
        target = out.target
        identity = identify(target.box if target is not None else None, views)
        self.visible_frames += int(visible)
        self.correct_frames += int(visible and identity == self.target_index)
        if target is None:
            self.target_lost_seconds += dt
        elif identity is not None and identity != self.target_index:
            self.wrong_person_seconds += dt
        if identity is not None:
            if self._last_identity is not None and identity != self._last_identity:
                self.id_switches += 1
            self._last_identity = identity
        if target is not None and truth.box is not None:
            self.centre_errors.append(float(np.linalg.norm(centre(target.box) - centre(truth.box))))
        if target is not None and identity == self.target_index:
            estimated = np.hypot(*odom_to_base(target.position, odom_pose)[0])
            actual = np.hypot(*odom_to_base(people_xy[self.target_index], robot_pose)[0])
            self.distance_errors.append(abs(float(estimated - actual)))
        return identity

    def summary(self) -> dict:
        def median(values):
            return round(float(np.median(values)), 4) if values else None

        ratio = self.correct_frames / self.visible_frames if self.visible_frames else None
        return {
            "target_correct_ratio": round(ratio, 4) if ratio is not None else None,
            "target_visible_frames": self.visible_frames,
            "wrong_person_seconds": round(self.wrong_person_seconds, 3),
            "target_lost_seconds": round(self.target_lost_seconds, 3),
            "id_switches": self.id_switches,
            "box_center_error_px_median": median(self.centre_errors),
            "distance_error_m_median": median(self.distance_errors),
            "skipped_frames": self.skipped_frames,
            "rejected_detections": self.rejected_detections,
        }


@dataclass
class StageTiming:
    """Wall-clock ms of each pipeline stage (mpf.pipeline.STAGES), per delivered frame."""

    stage_ms: dict[str, list[float]] = field(default_factory=lambda: {s: [] for s in STAGES})

    def on_frame(self, out: PipelineOutput) -> None:
        for stage, ms in out.ms.items():
            self.stage_ms[stage].append(ms)

    def summary(self) -> dict:
        """timing.json's ``ms_per_frame``: mean ms per stage (None for a stage never run)."""
        return {"ms_per_frame": {s: round(float(np.mean(v)), 3) if v else None for s, v in self.stage_ms.items()}}


FRAME_COLUMNS = ("t", "t_delivered", "skipped", "state", "target_id", "target_score",
                 "target_u_tl", "target_v_tl", "target_u_br", "target_v_br", "target_x", "target_y",
                 "target_vx", "target_vy", "target_is", "detections", "tracks", "cmd_v", "cmd_w")
TIMING_COLUMNS = ("t",) + tuple(f"ms_{s}" for s in STAGES)
"""timing.csv: the frame's capture stamp (s, as frames.csv's t) and each stage's wall ms."""


def frame_row(out: PipelineOutput, delivered_at: float, identity_name: str | None) -> dict:
    """One frames.csv row: the pipeline's state and estimate for a delivered frame."""
    row = {"t": out.stamp, "t_delivered": delivered_at, "skipped": out.skipped or "",
           "state": out.reid.state.value if out.reid is not None else "",
           "detections": len(out.detections), "tracks": len(out.tracks),
           "cmd_v": out.command.v, "cmd_w": out.command.w, "target_is": identity_name or ""}
    if out.target is not None:
        t = out.target
        row.update({"target_id": t.track_id, "target_score": t.score,
                    "target_x": float(t.position[0]), "target_y": float(t.position[1]),
                    "target_vx": float(t.velocity[0]), "target_vy": float(t.velocity[1])})
        row.update({f"target_{k}": float(v) for k, v in zip(("u_tl", "v_tl", "u_br", "v_br"), t.box)})
    return row


def timing_row(out: PipelineOutput) -> dict:
    """One timing.csv row: a frame's stage timings (ms; empty for a stage not run)."""
    return {"t": out.stamp, **{f"ms_{s}": out.ms.get(s) for s in STAGES}}
