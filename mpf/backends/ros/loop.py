"""The robot node's message intake, free of ROS: messages in, frames with their
detections out to the one ``mpf.follow_loop.FollowLoop``.

The node feeds ``RosInputs`` messages with their arrival time ``now`` (s, the node's
clock) and calls ``tick(now)`` (the follow loop's) at a fixed rate; whatever happens to
the inputs, ``tick`` returns a command that passed ``SafetyGuard.gate``. A frame reaches
the follow loop only with a valid camera_info (intrinsics), odometry, a valid image and,
with an external detector, the detection message of the same stamp; the image watchdog
counts such frames only, so bad or missing input of any stream stops the robot within
``image_timeout``. Methods are thread-safe: callbacks may come from several threads
while the pipeline step runs (in the node, a worker thread takes jobs from a ``JobSlot``).
"""
from __future__ import annotations

import threading
import time
from collections import Counter, OrderedDict
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from mpf.backends.bag.frames import interpolate_odometry
from mpf.backends.ros import convert
from mpf.backends.ros.config import RobotNodeConfig
from mpf.camera import CameraIntrinsics, CameraModel, CameraMount
from mpf.follow_loop import FollowLoop
from mpf.pipeline import PipelineOutput
from mpf.types import Command, Detection, Frame, Odometry

ImageDetector = Callable[[np.ndarray], list[Detection]]
"""The node's own detector: (H, W, 3) uint8 RGB image in, person detections out."""

ODOMETRY_HISTORY = 200
"""Odometry messages kept for interpolation (4 s at the Dingo's 50 Hz)."""


class OdometryBuffer:
    """Recent odometry by stamp; ``at(stamp)`` interpolates between the two neighbours
    (mpf.backends.bag's interpolation), holding the nearest end outside them."""

    def __init__(self, size: int = ODOMETRY_HISTORY):
        self._size = size
        self._stamps: list[int] = []
        self._odom: list[Odometry] = []

    @property
    def latest(self) -> Odometry | None:
        return self._odom[-1] if self._odom else None

    def add(self, odom: Odometry) -> None:
        """Append ``odom``; one older than the newest restarts the buffer (clock jump)."""
        key = int(round(odom.stamp * 1e9))
        if self._stamps and key < self._stamps[-1]:
            self._stamps, self._odom = [], []
        self._stamps.append(key)
        self._odom.append(odom)
        if len(self._odom) > self._size:
            del self._stamps[0], self._odom[0]

    def at(self, stamp: float) -> Odometry | None:
        """Odometry at ``stamp`` (s); None when empty."""
        if not self._odom:
            return None
        return interpolate_odometry(self._stamps, self._odom, int(round(stamp * 1e9)))


class WarnThrottle:
    """At most one warning per kind per ``period`` seconds; counts every rejection."""

    def __init__(self, warn: Callable[[str], None], period: float):
        self._warn, self._period = warn, period
        self._last: dict[str, float] = {}
        self.counts: Counter[str] = Counter()

    def __call__(self, kind: str, message: str, now: float) -> None:
        self.counts[kind] += 1
        last = self._last.get(kind)
        if last is None or now - last >= self._period or now < last:
            self._last[kind] = now
            suffix = f" ({self.counts[kind]} rejected so far)" if self.counts[kind] > 1 else ""
            self._warn(f"{message}{suffix}")


@dataclass(frozen=True)
class Job:
    """A frame ready for the pipeline: its detections (external detector), the time (s,
    the node's clock) it became ready, and the same moment in wall time (s, perf_counter)."""

    frame: Frame
    detections: list[Detection] | None
    ready: float
    wall: float = field(default_factory=time.perf_counter)


class JobSlot:
    """The newest frame ready for the pipeline: ``put`` replaces an unprocessed one (the
    pipeline always works on the latest frame, so latency stays one step), ``take`` waits."""

    def __init__(self):
        self._job: Job | None = None
        self._ready = threading.Condition()
        self.replaced = 0

    def put(self, job: Job | None) -> None:
        if job is None:
            return
        with self._ready:
            self.replaced += int(self._job is not None)
            self._job = job
            self._ready.notify()

    def take(self, timeout: float) -> Job | None:
        """The job, or None after ``timeout`` (s, wall)."""
        with self._ready:
            if self._job is None:
                self._ready.wait(timeout)
            job, self._job = self._job, None
            return job


class RosInputs:
    """Messages of the node between callbacks, turned into the follow loop's inputs;
    ``detect`` is the node's own detector, None when detections come from another node."""

    def __init__(self, cfg: RobotNodeConfig, loop: FollowLoop, mount: CameraMount,
                 warn: Callable[[str], None], detect: ImageDetector | None = None):
        self.cfg = cfg
        self.loop = loop
        self.mount = mount
        self.rejections = WarnThrottle(warn, cfg.warn_period)
        self._detect = detect
        self._intrinsics: CameraIntrinsics | None = None
        self._odom = OdometryBuffer()
        self._images: OrderedDict[int, tuple[float, np.ndarray, float]] = OrderedDict()
        self._detections: OrderedDict[int, list[Detection]] = OrderedDict()
        self._seq = 0
        self._lock = threading.Lock()

    # --- intake -------------------------------------------------------------------
    def on_camera_info(self, msg, now: float) -> None:
        """A bad camera_info clears the intrinsics: no frame is processed until a good one."""
        with self._lock:
            try:
                self._intrinsics = convert.intrinsics_from_camera_info(msg)
            except convert.BadInput as exc:
                self._intrinsics = None
                self.rejections(exc.kind, str(exc), now)

    def on_odometry(self, msg, now: float) -> None:
        with self._lock:
            try:
                odom = convert.odometry_from_msg(msg)
            except convert.BadInput as exc:
                self.rejections(exc.kind, str(exc), now)
                return
            self._odom.add(odom)
        self.loop.on_odometry(odom, now)

    def on_image(self, msg, now: float, compressed: bool = False) -> Job | None:
        """Validate an image; returns the job to process when the frame is complete."""
        with self._lock:
            try:
                image = (convert.image_from_compressed if compressed else convert.image_from_msg)(msg)
                k = self._intrinsics
                if k is None:
                    raise convert.BadInput("image", "no valid camera_info yet")
                if image.shape[:2] != (k.height, k.width):
                    raise convert.BadInput("image", f"size {image.shape[1]}x{image.shape[0]} differs from "
                                                    f"camera_info's {k.width}x{k.height}")
            except convert.BadInput as exc:
                self.rejections(exc.kind, str(exc), now)
                return None
            key = convert.stamp_key(msg.header.stamp)
            entry = (convert.stamp_seconds(msg.header.stamp), image, now)
            if self._detect is not None:
                return self._job(entry, None, now)
            if key in self._detections:
                return self._job(entry, self._pop_through(self._detections, key), now)
            self._keep(self._images, key, entry)
            return None

    def on_detections(self, msg, now: float) -> Job | None:
        """Store or match an external detector's message; returns the job it completes."""
        with self._lock:
            try:
                detections = convert.detections_from_cloud(msg)
            except convert.BadInput as exc:
                self.rejections(exc.kind, str(exc), now)
                return None
            key = convert.stamp_key(msg.header.stamp)
            if key in self._images:
                return self._job(self._pop_through(self._images, key), detections, now)
            self._keep(self._detections, key, detections)
            return None

    # --- processing ----------------------------------------------------------------
    def process(self, job: Job, now: float) -> PipelineOutput | None:
        """Run the follow loop on ``job`` at ``now`` (s) (the node's own detector first,
        when it has one); its next tick re-predicts from this frame."""
        detections, detect_ms = job.detections, None
        if detections is None:
            start = time.perf_counter()
            detections = self._detect(job.frame.image)
            detect_ms = 1000.0 * (time.perf_counter() - start)
        out = self.loop.on_frame(job.frame, detections, now, detect_ms)
        if out is not None and out.skipped is not None:
            with self._lock:
                self.rejections("frame", f"frame skipped: {out.skipped}", now)
        return out

    # --- helpers (called with the lock held) -------------------------------------------
    def _job(self, entry: tuple[float, np.ndarray, float], detections: list[Detection] | None,
             now: float) -> Job | None:
        stamp, image, _ = entry
        odom = self._odom.at(stamp)
        if odom is None:
            self.rejections("odometry", "odometry: none received yet", now)
            return None
        frame = Frame(image, stamp, self._seq, CameraModel(self._intrinsics, self.mount), odom)
        self._seq += 1
        return Job(frame, detections, now)

    def _keep(self, store: OrderedDict, key: int, value) -> None:
        store[key] = value
        while len(store) > self.cfg.sync_queue:
            store.popitem(last=False)

    @staticmethod
    def _pop_through(store: OrderedDict, key: int):
        """Remove and return ``store[key]`` and drop every entry stored before it."""
        while True:
            k, value = store.popitem(last=False)
            if k == key:
                return value
