"""Pipeline variants run open-loop over the frames of a bag, side by side.

Each frame is detected once (the recorded detections, or an image detector) and every
variant's pipeline steps on it with the same detections, at ``now`` = the frame's
stamp and the frame's odometry; the commands are ignored. Per variant and frame the
result keeps what scoring needs: the reported target box, which person it is, and the
estimated and true target distances. Variants with the same appearance settings share
each frame's features (SharedAppearance): the first one pays for them, the others'
``features`` time is the cache look-up.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable, Iterable

import numpy as np

from mpf.backends.bag.frames import BagFrame
from mpf.evaluation.identity import identify
from mpf.pipeline import STAGES, Pipeline, PipelineConfig, PipelineOutput, build_pipeline
from mpf.safety import SafetyConfig
from mpf.tracker.geometry import odom_to_base
from mpf.types import Detection

FrameDetections = Callable[[BagFrame], list[Detection]]
"""Where a frame's detections come from (recorded ones or an image detector)."""


@dataclass(frozen=True)
class FrameResult:
    """One variant on one frame.

    box : the reported target box [u_tl, v_tl, u_br, v_br] px, or None.
    truth_box : the true target's visible box, or None (not in view or no ground truth).
    has_truth : the frame has ground truth.
    is_target : the reported target is the true target (best IoU >= 0.3).
    distances : (true, estimated) target distance from base_link (m) when is_target and
                the bag has the poses, else None.
    """

    seq: int
    stamp: float
    box: np.ndarray | None
    truth_box: np.ndarray | None
    has_truth: bool
    is_target: bool
    distances: tuple[float, float] | None


@dataclass
class VariantRun:
    """A variant's pipeline and its per-frame results and timings."""

    name: str
    pipeline: Pipeline
    results: list[FrameResult] = field(default_factory=list)
    stage_ms: dict[str, list[float]] = field(default_factory=lambda: {s: [] for s in STAGES})
    rejected_detections: int = 0

    def score(self, bag_frame: BagFrame, out: PipelineOutput) -> None:
        frame, truth = bag_frame.frame, bag_frame.truth
        box = None if out.target is None else np.asarray(out.target.box, float)
        for stage, ms in out.ms.items():
            self.stage_ms[stage].append(ms)
        self.rejected_detections += out.rejected_detections
        is_target, distances = False, None
        if truth is not None and box is not None:
            is_target = identify(box, [truth.box(i) for i in range(len(truth.names))]) == truth.target
            true_xy = truth.target_in_base()
            if is_target and true_xy is not None:
                estimated = odom_to_base(out.target.position, frame.odom.pose)[0]
                distances = (float(np.hypot(*true_xy)), float(np.hypot(*estimated)))
        self.results.append(FrameResult(frame.seq, frame.stamp, box,
                                        truth.target_box if truth is not None else None,
                                        truth is not None, is_target, distances))


class SharedAppearance:
    """One frame's appearance features (GRR descriptors or CCF maps) per (settings, box),
    computed once for all the variants that ask for them."""

    def __init__(self):
        self._cache: dict[tuple, object] = {}

    def new_frame(self) -> None:
        self._cache.clear()

    def attach(self, pipeline: Pipeline) -> None:
        """Route ``pipeline``'s feature computation through the cache."""
        cfg = pipeline.cfg
        settings = repr(cfg.ccf_maps) if cfg.reid.classifier == "ccf" else repr(cfg.features)
        compute = pipeline._appearance

        def appearance(image: np.ndarray, boxes: np.ndarray) -> list:
            keys = [(settings, np.asarray(b, float).tobytes()) for b in boxes]
            todo = [i for i, k in enumerate(keys) if k not in self._cache]
            if todo:
                for i, feature in zip(todo, compute(image, boxes[todo])):
                    self._cache[keys[i]] = feature
            return [self._cache[k] for k in keys]
        pipeline._appearance = appearance


def run_variants(frames: Iterable[BagFrame], variants: dict[str, PipelineConfig], detect: FrameDetections,
                 seed: int = 0, on_frame: Callable[[BagFrame, dict[str, PipelineOutput]], None] | None = None,
                 ) -> tuple[dict[str, VariantRun], list[float], tuple[int, int] | None]:
    """Run every variant over ``frames``; returns the runs, the detector's ms per frame and
    the (width, height) px of the first frame's image (None without frames).

    ``on_frame`` sees each frame with every variant's output (for a video).
    """
    runs = {name: VariantRun(name, build_pipeline(cfg, np.random.default_rng([seed, 0x9E1D]), SafetyConfig()))
            for name, cfg in variants.items()}
    shared = SharedAppearance()
    for run in runs.values():
        shared.attach(run.pipeline)
    detect_ms: list[float] = []
    size = None
    for bag_frame in frames:
        size = size or bag_frame.frame.image.shape[1::-1]
        shared.new_frame()
        start = time.perf_counter()
        current = detect(bag_frame)
        detect_ms.append(1000.0 * (time.perf_counter() - start))
        outputs = {}
        for name, run in runs.items():
            frame = bag_frame.frame
            out = run.pipeline.step(frame, current, frame.stamp, frame.odom)
            run.score(bag_frame, out)
            outputs[name] = out
        if on_frame is not None:
            on_frame(bag_frame, outputs)
    return runs, detect_ms, None if size is None else (int(size[0]), int(size[1]))
