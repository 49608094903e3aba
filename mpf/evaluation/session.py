"""One open-loop replay of a bag through pipeline variants: what `mpf replay` and
`mpf evaluate` run (evaluate = several variants, ground truth required, no video)."""
from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, field
from pathlib import Path

from tqdm import tqdm

from mpf.backends import topics as T
from mpf.backends.bag import BagFile, BagFrame, BagFrames
from mpf.backends.bag import messages as M
from mpf.camera import CameraIntrinsics, CameraMount
from mpf.configio import ConfigError, load, read_yaml
from mpf.evaluation.openloop import FrameDetections, run_variants
from mpf.evaluation.precision import paper_threshold
from mpf.evaluation.report import variant_metrics, write_outputs
from mpf.pipeline import PipelineConfig, PipelineOutput
from mpf.variants import load_pipeline_config

DETECTORS = ("recorded", "hog", "yolox")
TRUTH_TOPICS = {T.GT_TARGET: (M.STRING,), T.GT_PEOPLE_NAMES: (M.STRING,), T.GT_BOXES: (M.POINT_CLOUD,)}


@dataclass(frozen=True)
class CameraFile:
    """A ``--camera`` YAML file: the camera of a bag without camera_info or /tf_static."""

    intrinsics: CameraIntrinsics | None = field(default=None, metadata=dict(
        doc="width, height, fx, fy, cx, cy (px); default: D435i factory values at the image size"))
    mount: CameraMount = field(default_factory=CameraMount, metadata=dict(
        doc="camera_link pose in base_link: x, y, z (m), roll, pitch, yaw (rad)"))


def load_camera(path: str | None) -> CameraFile:
    """The fallback camera of a ``--camera`` file (all defaults without one)."""
    return CameraFile() if path is None else load(CameraFile, read_yaml(path), str(path))


def frame_detector(kind: str, bag: BagFile, cfg: PipelineConfig, missing: list[int]) -> FrameDetections:
    """Detections per frame: the bag's recorded ones (a frame without any counts in
    ``missing``) or an image detector built from ``cfg.detector``."""
    if kind == "recorded":
        bag.require({T.DETECTIONS: (M.POINT_CLOUD,)}, "--detector recorded")

        def recorded(bag_frame: BagFrame):
            if bag_frame.detections is None:
                missing.append(bag_frame.frame.seq)
                return []
            return bag_frame.detections
        return recorded
    from mpf.perception.detector import make_detector

    if kind == "yolox" and cfg.detector.yolox.model_path is None:
        raise ConfigError("--detector yolox", "", "needs detector.yolox.model_path (a YOLOX .onnx file) in --config")
    detector = make_detector(dataclasses.replace(cfg.detector, kind=kind))
    return lambda bag_frame: detector.detect(bag_frame.frame.image)


class ReplayVideo:
    """video.mp4 of one variant: its tracks and target, the true target's box, state."""

    def __init__(self, path: Path, fps: float, variant: str):
        self.path, self.fps, self.variant = path, fps, variant
        self._tmp = path.with_name(f".{path.stem}.tmp.mp4")
        self._writer = None

    def __call__(self, bag_frame: BagFrame, outputs: dict[str, PipelineOutput]) -> None:
        from mpf.video import Mp4Writer, draw_box, draw_pipeline, draw_text

        frame, out = bag_frame.frame, outputs[self.variant]
        if self._writer is None:
            self._writer = Mp4Writer(self._tmp, self.fps, (frame.image.shape[1], frame.image.shape[0]))
        image = frame.image.copy()
        truth = bag_frame.truth
        if truth is not None and truth.target_box is not None:
            draw_box(image, truth.target_box, (60, 200, 75), f"true {truth.names[truth.target]}", thickness=1)
        draw_pipeline(image, out)
        state = out.reid.state.value if out.reid is not None else "-"
        draw_text(image, [f"t {frame.stamp:7.2f} s  frame {frame.seq}", f"{self.variant} {state}"
                          + (f"  skipped: {out.skipped}" if out.skipped else "")])
        self._writer.write(image)

    def close(self, ok: bool) -> None:
        if self._writer is not None:
            self._writer.close()
            if ok:
                os.replace(self._tmp, self.path)
        self._tmp.unlink(missing_ok=True)


def replay_bag(bag_path: str | Path, variants: list[str], out: Path, detector: str | None = None,
               config: str | None = None, camera: str | None = None, image_topic: str | None = None,
               video: bool = False, require_truth: bool = False, seed: int = 0, progress: bool = True,
               warn=print) -> dict:
    """Run ``variants`` open-loop over the bag's frames and write the outputs to ``out``
    (result files, metrics.json, precision.png with ground truth, video.mp4 of the first
    variant with ``video``); returns the metrics. ``detector`` None = recorded when the
    bag has detections, else hog. Every input is validated before ``out`` is touched."""
    if detector is not None and detector not in DETECTORS:
        raise ConfigError("--detector", "", f"{detector!r} is not allowed; one of {', '.join(DETECTORS)}")
    configs = {name: load_pipeline_config(name, config) for name in dict.fromkeys(variants)}
    fallback = load_camera(camera)
    with BagFile(bag_path) as bag:
        if require_truth:
            bag.require(TRUTH_TOPICS, "evaluation (ground truth)")
        frames = BagFrames(bag, image_topic, fallback.intrinsics, fallback.mount if camera else None)
        kind = detector or ("recorded" if frames.has_detections else "hog")
        missing: list[int] = []
        detect = frame_detector(kind, bag, next(iter(configs.values())), missing)
        for line in frames.warnings:
            warn(f"warning: {line}")
        fps = (len(frames) - 1) / bag.seconds if bag.seconds > 0 and len(frames) > 1 else 15.0
        overlay = ReplayVideo(out / "video.mp4", fps, next(iter(configs))) if video else None
        out.mkdir(parents=True, exist_ok=True)
        bar = tqdm(frames, total=len(frames), unit="frame", disable=not progress, leave=False, mininterval=0.5)
        ok = False
        try:
            runs, detect_ms, size = run_variants(bar, configs, detect, seed, overlay)
            ok = True
        finally:
            bar.close()
            if overlay is not None:
                overlay.close(ok)
        summary = {"bag": str(bag_path), "image_topic": frames.image_topic, "detector": kind,
                   "frames": len(frames), "seed": seed, "frames_without_detections": len(missing) if kind == "recorded" else None,
                   "ground_truth": frames.has_truth, **bag.damage(), "image_size": size,
                   "paper_threshold_px": None if size is None else paper_threshold(size[0]),
                   "variants": {name: variant_metrics(run, detect_ms, size and size[0])
                                for name, run in runs.items()}}
    return write_outputs(out, runs, len(frames), summary)

