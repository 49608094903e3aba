"""The ROS 1 robot node: rospy subscribers and publishers around ``mpf.follow_loop.FollowLoop``
(messages reach it through ``mpf.backends.ros.loop.RosInputs``).

Threads: rospy runs each subscriber's callback in its own thread; the callback that
completes a frame (image, or detections with an external detector) puts it into a
``JobSlot``, and one worker thread runs the pipeline on the newest frame there; a ``rospy.Timer`` at ``cfg.rate`` publishes the gated command whatever the inputs do;
the main thread waits for SIGINT/SIGTERM (or rospy shutdown) and then publishes zero
commands before leaving. Clock: ROS time (sim time under /use_sim_time).
"""
from __future__ import annotations

import signal
import statistics
import threading
import time
from collections import deque
from pathlib import Path

import numpy as np

from mpf.backends.bag.frames import mount_from_tf
from mpf.backends.bag.messages import quaternion_matrix
from mpf.backends.ros import convert
from mpf.backends.ros.config import RobotNodeConfig
from mpf.backends.ros.loop import Job, JobSlot, RosInputs
from mpf.camera import CameraMount
from mpf.follow_loop import FollowLoop
from mpf.logio import write_json_atomic
from mpf.pipeline import PipelineConfig, PipelineOutput, build_pipeline

NODE_NAME = "mpf_robot"
FINAL_ZEROS = 3
"""Zero commands published at shutdown, FINAL_GAP apart (s, wall)."""
FINAL_GAP = 0.05
STATS_WINDOW = 10_000
"""Frames the timing statistics keep."""


class RobotNode:
    """Build with the node and pipeline configs after ``rospy.init_node``; ``spin`` blocks."""

    def __init__(self, cfg: RobotNodeConfig, pipeline_cfg: PipelineConfig):
        import rospy
        from geometry_msgs.msg import PointStamped, Twist
        from sensor_msgs.msg import CameraInfo, CompressedImage, Image, PointCloud2
        from nav_msgs.msg import Odometry
        from std_msgs.msg import Bool, String

        self.rospy, self.cfg = rospy, cfg
        self._Twist, self._PointStamped, self._String, self._Image = Twist, PointStamped, String, Image
        t = cfg.topics
        self.mount = self._camera_mount()
        detect = None
        if cfg.detections_topic is None:
            from mpf.perception.detector import make_detector

            detect = make_detector(pipeline_cfg.detector).detect
        pipeline = build_pipeline(pipeline_cfg, np.random.default_rng([cfg.seed, 0x9E1D]), cfg.safety)
        self.follow = FollowLoop(pipeline, cfg.safety)
        self.inputs = RosInputs(cfg, self.follow, self.mount, rospy.logwarn, detect)
        self.jobs = JobSlot()
        self._running = True
        self._worker = threading.Thread(target=self._work, name="mpf-pipeline", daemon=True)
        self.frames = 0
        self.stats = {k: deque(maxlen=STATS_WINDOW) for k in ("ms_pipeline", "ms_ready_to_cmd", "ms_stamp_to_cmd")}
        self._cmd_pub = rospy.Publisher(t.cmd_vel, Twist, queue_size=1)
        self._target_pub = rospy.Publisher(t.target, PointStamped, queue_size=5)
        self._state_pub = rospy.Publisher(t.reid_state, String, queue_size=5)
        self._debug_pub = rospy.Publisher(t.debug_image, Image, queue_size=1) if cfg.debug_image else None
        self._publish_lock = threading.Lock()
        self._reason: str | None = "starting"
        self._subs = [
            rospy.Subscriber(t.camera_info, CameraInfo, lambda m: self.inputs.on_camera_info(m, self._now()),
                             queue_size=1),
            rospy.Subscriber(t.odometry, Odometry, lambda m: self.inputs.on_odometry(m, self._now()), queue_size=10),
            rospy.Subscriber(t.e_stop, Bool, self._on_e_stop, queue_size=10),
            rospy.Subscriber(t.pause, Bool, lambda m: self.follow.on_pause(m.data), queue_size=10),
        ]
        compressed = t.transport == "compressed"
        self._subs.append(rospy.Subscriber(
            t.image_topic(), CompressedImage if compressed else Image,
            lambda m: self.jobs.put(self.inputs.on_image(m, self._now(), compressed)),
            queue_size=1, buff_size=1 << 24))
        if detect is None:
            self._subs.append(rospy.Subscriber(
                cfg.detections_topic, PointCloud2, lambda m: self.jobs.put(self.inputs.on_detections(m, self._now())),
                queue_size=cfg.sync_queue))
        self._timer = rospy.Timer(rospy.Duration(1.0 / cfg.rate), lambda _: self._publish_command())
        self._worker.start()

    def _now(self) -> float:
        return self.rospy.get_time()

    def _camera_mount(self) -> CameraMount:
        """The base -> optical transform from /tf_static, or the configured mount."""
        cfg, rospy = self.cfg, self.rospy
        if not cfg.mount_from_tf:
            return cfg.camera_mount
        from tf2_msgs.msg import TFMessage

        static: dict[str, tuple[str, np.ndarray, np.ndarray]] = {}  # child -> (parent, R, t)
        found = threading.Event()

        def on_static(msg) -> None:
            for tf in msg.transforms:
                p = tf.transform.translation
                static[tf.child_frame_id.lstrip("/")] = (tf.header.frame_id.lstrip("/"),
                                                         quaternion_matrix(tf.transform.rotation),
                                                         np.array([p.x, p.y, p.z]))
            if mount_from_tf(dict(static), cfg.frames.optical) is not None:
                found.set()

        sub = rospy.Subscriber("/tf_static", TFMessage, on_static, queue_size=10)
        found.wait(cfg.tf_wait)
        sub.unregister()
        mount = mount_from_tf(dict(static), cfg.frames.optical)
        if mount is None:
            rospy.logwarn(f"no TF base_link -> {cfg.frames.optical} within {cfg.tf_wait} s; "
                          f"using the configured camera mount {cfg.camera_mount}")
            return cfg.camera_mount
        rospy.loginfo(f"camera mount from TF: {mount}")
        return mount

    def _on_e_stop(self, msg) -> None:
        self.follow.on_e_stop(msg.data)
        if msg.data:
            self._publish_command()  # stop at once, not at the next tick

    def _publish_command(self) -> None:
        """Publish the gated command; log each change of the reason it is zeroed."""
        with self._publish_lock:
            now = self._now()
            command, reason = self.follow.tick(now)
            if reason != self._reason:
                what = "stopped: " + reason if reason else "moving"
                self.rospy.loginfo(f"{self.rospy.get_name()}: {what} at {now:.3f}")
                self._reason = reason
            msg = self._Twist()
            msg.linear.x, msg.angular.z = command.v, command.w
            self._cmd_pub.publish(msg)

    def _work(self) -> None:
        """The pipeline thread: the newest complete frame, its command published at once,
        then target, Re-ID state and overlay."""
        while self._running:
            job = self.jobs.take(0.1)
            if job is not None:
                self._run(job)

    def _run(self, job: Job) -> None:
        start = time.perf_counter()
        out = self.inputs.process(job, self._now())
        processed = time.perf_counter()
        self._publish_command()
        done = time.perf_counter()
        s = self.stats
        self.frames += 1
        s["ms_pipeline"].append(1000.0 * (processed - start))
        s["ms_ready_to_cmd"].append(1000.0 * (done - job.wall))
        s["ms_stamp_to_cmd"].append(1000.0 * (self._now() - job.frame.stamp))
        self._publish_outputs(out, job)

    def _publish_outputs(self, out: PipelineOutput, job: Job) -> None:
        rospy = self.rospy
        stamp = rospy.Time(*convert.time_fields(job.frame.stamp))
        self._state_pub.publish(self._String(out.reid.state.value if out.reid is not None else ""))
        if out.target is not None:
            point = self._PointStamped()
            point.header.stamp, point.header.frame_id = stamp, self.cfg.frames.odom
            point.point.x, point.point.y = (float(v) for v in out.target.position)
            self._target_pub.publish(point)
        if self._debug_pub is not None:
            from mpf.backends.ros.debug_image import draw_debug

            image = self._Image(**convert.image_to_fields(draw_debug(job.frame.image, out)))
            image.header.stamp, image.header.frame_id = stamp, self.cfg.frames.optical
            self._debug_pub.publish(image)

    def spin(self, stop: threading.Event) -> None:
        """Run until ``stop`` is set or ROS shuts down; then stop the robot and leave."""
        while not stop.wait(0.1) and not self.rospy.is_shutdown():
            pass
        for sub in self._subs:
            sub.unregister()
        self.follow.shutdown()
        self._running = False
        self._worker.join(5.0)
        self._timer.shutdown()
        for _ in range(FINAL_ZEROS):
            self._publish_command()
            time.sleep(FINAL_GAP)
        self.rospy.signal_shutdown("mpf robot stopped")

    def summary(self) -> dict:
        """Frames processed, timings (ms: mean and 95th percentile over the last
        STATS_WINDOW frames) and rejected inputs."""
        def stat(values):
            values = list(values)
            if not values:
                return None
            q = statistics.quantiles(values, n=20)[-1] if len(values) > 1 else values[0]
            return {"mean": round(statistics.fmean(values), 2), "p95": round(q, 2)}

        s = self.stats
        return {"frames": self.frames, "ms_per_frame": stat(s["ms_pipeline"]),
                "frames_replaced": self.jobs.replaced,
                "latency_ready_to_cmd_ms": stat(s["ms_ready_to_cmd"]),
                "latency_stamp_to_cmd_ms": stat(s["ms_stamp_to_cmd"]),
                "rejected": dict(self.inputs.rejections.counts), "camera_mount": vars(self.mount)}


def start_node() -> threading.Event:
    """``rospy.init_node`` with roslaunch's arguments from sys.argv (``__name:=``,
    ``__ns:=``, remappings); returns the event SIGINT/SIGTERM set."""
    import rospy

    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    rospy.init_node(NODE_NAME, disable_signals=True)
    return stop


def config_param() -> tuple[object, str]:
    """The node's ``~config`` parameter (None when unset) and its resolved name."""
    import rospy

    return rospy.get_param("~config", None), rospy.resolve_name("~config")


def run_node(cfg: RobotNodeConfig, pipeline_cfg: PipelineConfig, stop: threading.Event,
             stats_path: str | None = None) -> int:
    """Follow (the node started by ``start_node``) until ``stop``, publish zero, write
    ``stats_path`` (JSON)."""
    import rospy

    node = RobotNode(cfg, pipeline_cfg)
    name = rospy.get_name()
    rospy.loginfo(f"{name}: following (detections: {cfg.detections_topic or 'own detector'}; "
                  f"cmd_vel: {rospy.resolve_name(cfg.topics.cmd_vel)})")
    node.spin(stop)
    summary = node.summary()
    rospy.loginfo(f"{name}: stopped; {summary}")
    if stats_path is not None:
        write_json_atomic(Path(stats_path), summary)
    return 0
