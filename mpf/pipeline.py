"""The MPF pipeline: tracker -> target Re-ID -> following controller, on a frame's
detections.

``build_pipeline`` makes each stage from the frozen ``PipelineConfig`` and the robot's
safety limits and passes them in. ``Pipeline.step(frame, detections, now, odom)`` runs
one delivered frame with the detections found in it (as ByteTrack's ``update`` takes
its detections: a real detector from ``mpf.perception``, an external detector node or
the simulator's segmentation oracle, whoever runs it) and returns the command together
with everything a log or an overlay needs; ``Pipeline.command`` re-predicts between
frames. ``mpf.follow_loop.FollowLoop`` drives both.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from mpf.controller.follow import FollowConfig, FollowController
from mpf.controller.steering import Steering
from mpf.perception.ccf import CcfConfig as CcfMapConfig, ccf_maps
from mpf.perception.detector import DetectorConfig
from mpf.perception.features import FeatureConfig, make_feature_extractor
from mpf.reid.candidate import Candidate
from mpf.reid.state_machine import ReidOutput, ReidState, ReidStateMachine
from mpf.reid.variants import ReidConfig, build_reid
from mpf.tracker import HeightTracker, HeightTrackerConfig, Track, WidthTracker, WidthTrackerConfig
from mpf.safety import SafetyConfig
from mpf.tracker.geometry import odom_to_base
from mpf.tracker.unclaimed import unclaimed_points
from mpf.types import Command, Detection, Frame, Odometry, TargetEstimate

STAGES = ("detect", "features", "track", "reid", "control")


@dataclass(frozen=True)
class PipelineConfig:
    """Every parameter of the pipeline; the named variants are instances of it."""

    tracker: Literal["width", "height"] = field(default="width", metadata=dict(
        doc="width-based tracking (the paper) or height-based tracking (Koide et al.)"))
    width_tracker: WidthTrackerConfig = field(default_factory=WidthTrackerConfig)
    height_tracker: HeightTrackerConfig = field(default_factory=HeightTrackerConfig)
    features: FeatureConfig = field(default_factory=FeatureConfig, metadata=dict(
        doc="global descriptor of the GRR classifier"))
    ccf_maps: CcfMapConfig = field(default_factory=CcfMapConfig, metadata=dict(
        doc="channel maps of the CCF classifier"))
    reid: ReidConfig = field(default_factory=ReidConfig)
    controller: FollowConfig = field(default_factory=FollowConfig)
    obstacle_memory: float = field(default=2.0, metadata=dict(
        doc="a person other than the target whose track ended (she left the view, e.g. beside "
            "the robot at close range) still caps the speed, where she was last seen, for this long",
        unit="s", range=(0.0, 30.0)))
    unclaimed_caps: bool = field(default=False, metadata=dict(
        doc="every detection no confirmed track took (a person just come into view, one whose "
            "box is cut by the image's side) caps the speed too, where she may stand "
            "(mpf.tracker.unclaimed); off: only tracks do (docs/pipeline.md has what it did)"))
    detector: DetectorConfig = field(default_factory=DetectorConfig, metadata=dict(
        doc="image detector on the real robot and in replays (the simulator uses its oracle)"))


@dataclass(frozen=True)
class PipelineOutput:
    """What one frame produced; ``skipped`` names why a frame was not processed."""

    stamp: float
    command: Command
    skipped: str | None = None
    detections: tuple[Detection, ...] = ()
    rejected_detections: int = 0
    tracks: tuple[Track, ...] = ()
    reid: ReidOutput | None = None
    target: TargetEstimate | None = None
    ms: dict[str, float] = field(default_factory=dict)


class Pipeline:
    """Stateful pipeline of the parts passed in (``build_pipeline`` makes them from a
    config); call ``step`` once per delivered frame, in order."""

    def __init__(self, cfg: PipelineConfig, tracker: WidthTracker | HeightTracker, features,
                 reid: ReidStateMachine, steering: Steering):
        self.cfg = cfg
        self._tracker = tracker
        self._uses_ccf = features is None
        self._features = features
        self._reid = reid
        self._steering = steering
        self.skipped_frames = 0

    @property
    def reid(self) -> ReidStateMachine:
        """The Re-ID stage (for inspection: its state, target and classifier)."""
        return self._reid

    def step(self, frame: Frame, detections: list[Detection], now: float, odom: Odometry,
             hold: bool = False, detect_ms: float | None = None) -> PipelineOutput:
        """Process ``frame`` and the ``detections`` found in it at time ``now`` (s) with the
        latest odometry ``odom``; ``detect_ms`` (wall ms the detector took, if the caller
        ran one) is reported as the detect stage.

        With ``hold`` the robot is to stand still (e.g. while the target is introduced):
        perception and Re-ID run, the command is zero.
        """
        problem = frame_problem(frame)
        if problem is not None:
            self.skipped_frames += 1
            return PipelineOutput(frame.stamp, self.command(now, odom, hold), skipped=problem)
        ms: dict[str, float] = {}
        clock = time.perf_counter()

        def lap(stage: str) -> None:
            nonlocal clock
            tick = time.perf_counter()
            ms[stage] = 1000.0 * (tick - clock)
            clock = tick

        raw = detections
        detections = sanitize(raw, frame.camera.intrinsics.width, frame.camera.intrinsics.height)
        if detect_ms is not None:
            ms["detect"] = detect_ms
        tracks = self._tracker.update(detections, frame.camera, frame.odom, frame.stamp)
        lap("track")
        matched = [t for t in tracks if t.confirmed and t.detection_index is not None]
        appearance = self._appearance(frame.image, np.array([t.box for t in matched]).reshape(-1, 4))
        lap("features")
        reid = self._reid_step(frame, tracks, matched, appearance)
        self._remember_others(tracks, reid.target_id, frame.stamp)
        if self.cfg.unclaimed_caps:
            target = self._steering.target
            self._steering.sighted = unclaimed_points(detections, tracks, frame.camera, frame.odom.pose,
                                                      self.cfg.width_tracker.observation,
                                                      None if target is None else target.box)
        lap("reid")
        command = self.command(now, odom, hold)
        lap("control")
        return PipelineOutput(frame.stamp, command, None, tuple(detections), len(raw) - len(detections),
                              tuple(tracks), reid, self._steering.target, ms)

    def _appearance(self, image: np.ndarray, boxes: np.ndarray) -> list[np.ndarray]:
        if len(boxes) == 0:
            return []
        if self._uses_ccf:
            return ccf_maps(image, boxes, self.cfg.ccf_maps)
        return list(self._features.extract(image, boxes))

    def _reid_step(self, frame: Frame, tracks, matched, appearance) -> ReidOutput:
        """Re-ID on the tracks seen in this frame. While the target's track lives but
        missed this frame's detections, the state is held (the track coasts); the
        target is lost when its track is deleted or scores below delta_switch. The
        initial target is only picked in a frame where the nearest live track is a
        candidate (confirmed and detected), so a person not yet confirmed is not
        passed over for someone farther away."""
        live = {t.id: t for t in tracks}
        target_id = self._reid.target_id
        coasting = (self._reid.state is ReidState.TRACKING and target_id in live
                    and live[target_id].detection_index is None)
        nearest = min(tracks, key=lambda t: np.hypot(*odom_to_base(t.position, frame.odom.pose)[0]),
                      default=None)
        waiting = self._reid.state is ReidState.INITIAL and nearest is not None and nearest not in matched
        if coasting or waiting:
            target = self._steering.target
            reid = ReidOutput(self._reid.state, target_id, target.score if target else None, {})
        else:
            candidates = [Candidate(t.id, t.box, odom_to_base(t.position, frame.odom.pose)[0], a)
                          for t, a in zip(matched, appearance)]
            reid = self._reid.step(candidates, frame.camera.intrinsics.height)
        track = live.get(reid.target_id) if reid.target_id is not None else None
        self._steering.target = None if track is None else TargetEstimate(
            frame.stamp, track.id, track.position, track.velocity, track.box, reid.target_score,
            track.last_update)
        return reid

    def command(self, now: float, odom: Odometry, hold: bool = False) -> Command:
        """The controller's command at ``now`` (s) from the latest estimates, predicted to
        now and seen from ``odom`` (``mpf.controller.steering``); call it between frames too."""
        return self._steering.command(now, odom, hold)

    def _remember_others(self, tracks, target_id: int | None, stamp: float) -> None:
        """Keep every confirmed non-target track (odom position and velocity at ``stamp``)
        and, for obstacle_memory seconds after it was last kept, its last state; the
        target is never kept."""
        others = self._steering.others
        for t in tracks:
            if t.id != target_id and t.confirmed:
                others[t.id] = (stamp, t.position.copy(), t.velocity.copy())
        live = {t.id for t in tracks}
        self._steering.others = {i: seen for i, seen in others.items() if i != target_id
                                 and (i in live or stamp - seen[0] <= self.cfg.obstacle_memory)}


def build_pipeline(cfg: PipelineConfig, rng: np.random.Generator, robot: SafetyConfig) -> Pipeline:
    """The pipeline of ``cfg``'s parts (``rng`` draws the Re-ID samples); the controller
    drives within the robot's limits ``robot`` (mpf.backends.ros.config.RobotNodeConfig.safety)."""
    tracker = WidthTracker(cfg.width_tracker) if cfg.tracker == "width" else HeightTracker(cfg.height_tracker)
    features = None if cfg.reid.classifier == "ccf" else make_feature_extractor(cfg.features)
    return Pipeline(cfg, tracker, features, build_reid(cfg.reid, rng),
                    Steering(FollowController(cfg.controller, robot)))


def frame_problem(frame: Frame) -> str | None:
    """Why a frame cannot be processed (wrong shape, type, size, bad stamp), or None."""
    image, k = frame.image, frame.camera.intrinsics
    if not isinstance(image, np.ndarray) or image.dtype != np.uint8:
        return "image is not a uint8 array"
    if image.ndim != 3 or image.shape[2] != 3:
        return f"image shape {image.shape} is not (H, W, 3)"
    if image.shape[:2] != (k.height, k.width):
        return f"image size {image.shape[1]}x{image.shape[0]} differs from the camera's {k.width}x{k.height}"
    pose = frame.odom.pose
    if not all(math.isfinite(v) for v in (frame.stamp, pose.x, pose.y, pose.yaw)):
        return "stamp or odometry is not finite"
    return None


def sanitize(detections: list[Detection], width: int, height: int) -> list[Detection]:
    """Drop detections with non-finite or degenerate boxes; clip the rest to the image."""
    out = []
    for d in detections:
        box = np.asarray(d.box, float)
        if box.shape != (4,) or not np.isfinite(box).all() or not math.isfinite(d.score):
            continue
        box = np.clip(box, [0, 0, 0, 0], [width, height, width, height])
        if box[2] - box[0] < 2.0 or box[3] - box[1] < 2.0:
            continue
        out.append(Detection(box, float(d.score), d.keypoints))
    return out
