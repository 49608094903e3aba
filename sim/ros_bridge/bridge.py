"""`mpf sim-ros`: one scenario run as a ROS 1 node that looks like a Dingo with a RealSense.

Clock: the node sets /use_sim_time and publishes /clock (sim time) at every control
step and frame delivery; paced to ``rate`` x real time, or unpaced with ``fast``. Start
robot nodes after it (rospy reads /use_sim_time at init).

Published per 50 Hz control step: /clock, odometry (wheel odometry, odom -> base_link)
and /tf odom -> base_link. Per delivered frame (header stamp = capture time, frame
camera_color_optical_frame): the rgb8 image (and jpeg CompressedImage with
``compressed``), camera_info and the seeded oracle detections (topics.DETECTIONS). Per
captured frame: ground truth (topics.GT_PEOPLE, GT_ROBOT, GT_BOXES). Once, latched:
/tf_static base_link -> camera_link -> optical frame, GT_TARGET, GT_PEOPLE_NAMES, and
topics.PAUSE (true until the scenario's follow.start_after, when it is > 0).

Subscribed: /cmd_vel (each Twist is a base command at its arrival's sim time; the base
stops after its 0.25 s cmd_vel timeout), topics.TARGET (scored, see scoring.py) and
topics.SIM_CAMERA_ENABLED (test hook: false stops the camera stream).
"""
from __future__ import annotations

import signal
import threading
import time
from collections import deque
from pathlib import Path
from typing import Callable

import numpy as np
import rospy
from geometry_msgs.msg import PointStamped, PoseArray, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, PointCloud2
from std_msgs.msg import Bool, String
from tf2_msgs.msg import TFMessage

from mpf.backends import topics as T
from mpf.backends import encode as E
from mpf.backends.bag.messages import matrix_quaternion
from mpf.backends.ros.convert import stamp_seconds
from mpf.camera import OPTICAL_FROM_LINK
from mpf.logio import CsvLog, write_json_atomic
from mpf.pipeline import PipelineOutput
from mpf.types import Command
from sim.backend import Capture, Delivery, SimRobot
from sim.detector import OracleDetector
from sim.episode import EpisodeSummary, prepare_output, prepare_world, wall_timing
from sim.metrics import FollowMetrics
from sim.observers import FollowScoring, GroundTruthLog, Progress
from sim.record import gt_box_rows
from sim.ros_bridge.scoring import TargetScoring
from sim.runner import Episode, Observer
from sim.world import World

NODE_NAME = "mpf_sim"
OUT_FILES = ("metrics.json", "timing.json", "groundtruth.csv", "commands.csv")
COMMAND_COLUMNS = ("t", "v", "w")
"""commands.csv: arrival sim time (s) and the Twist's linear.x (m/s) and angular.z (rad/s)."""
FINAL_WAIT = 0.2
"""Wall seconds to collect commands and points still in flight after the last frame."""


class Publisher:
    """A rospy publisher of ``mpf.backends.encode`` messages (rospy.Publisher's arguments)."""

    def __init__(self, topic: str, msg_class, **options):
        self._pub = rospy.Publisher(topic, msg_class, **options)

    def publish(self, msg: E.Fields) -> None:
        self._pub.publish(E.to_rospy(msg))

    def get_num_connections(self) -> int:
        return self._pub.get_num_connections()


class SimRosBridge(Observer):
    """Publishers, subscribers and the pacing of one simulated episode on ``robot``: the
    robot node's commands reach the base at each control step; frames are published
    with the detections of ``detector``."""

    def __init__(self, world: World, robot: SimRobot, detector: OracleDetector, rate: float | None,
                 compressed: bool, start_after: float):
        self.world, self.robot, self.detector = world, robot, detector
        self.rate, self.compressed, self.start_after = rate, compressed, start_after
        self.sim_now = 0.0
        self.camera_enabled = True
        self.published = 0
        self.camera_events: list[dict] = []
        self._camera_on = True
        self._last_image_t: float | None = None
        self._lock = threading.Lock()
        self._command: Command | None = None
        self.commands: deque[tuple[float, float, float]] = deque()
        self.targets: deque[tuple[float, np.ndarray]] = deque()
        self._wall0: float | None = None
        self._paused = start_after > 0
        pub = Publisher
        self.clock = pub("/clock", Clock, queue_size=10)
        self.image = pub(T.IMAGE, Image, queue_size=2)
        self.compressed_image = pub(T.COMPRESSED_IMAGE, CompressedImage, queue_size=2) if compressed else None
        self.info = pub(T.CAMERA_INFO, CameraInfo, queue_size=2)
        self.detections = pub(T.DETECTIONS, PointCloud2, queue_size=5)
        self.odometry = pub(T.ODOMETRY, Odometry, queue_size=10)
        self.tf = pub("/tf", TFMessage, queue_size=10)
        self.people = pub(T.GT_PEOPLE, PoseArray, queue_size=5)
        self.truth_robot = pub(T.GT_ROBOT, Odometry, queue_size=5)
        self.boxes = pub(T.GT_BOXES, PointCloud2, queue_size=5)
        self.pause = pub(T.PAUSE, Bool, queue_size=1, latch=True)
        latched = {name: pub(name, String, queue_size=1, latch=True) for name in (T.GT_TARGET, T.GT_PEOPLE_NAMES)}
        latched[T.GT_TARGET].publish(E.string(world.names[world.target_index]))
        latched[T.GT_PEOPLE_NAMES].publish(E.string(",".join(world.names)))
        self._latched = latched
        mount = world.camera.mount
        self.tf_static = pub("/tf_static", TFMessage, queue_size=1, latch=True)
        self.tf_static.publish(E.tf_message(0.0, [
            (T.BASE_FRAME, T.CAMERA_FRAME, mount.translation(), matrix_quaternion(mount.rotation())),
            (T.CAMERA_FRAME, T.OPTICAL_FRAME, np.zeros(3), matrix_quaternion(OPTICAL_FROM_LINK.T))]))
        if self._paused:
            self.pause.publish(E.boolean(True))
        self.cmd_sub = rospy.Subscriber(T.CMD_VEL, Twist, self._on_cmd, queue_size=10)
        self._subs = [self.cmd_sub,
                      rospy.Subscriber(T.TARGET, PointStamped, self._on_target, queue_size=20),
                      rospy.Subscriber(T.SIM_CAMERA_ENABLED, Bool, self._on_camera, queue_size=5)]

    # --- callbacks (rospy threads) ----------------------------------------------------
    def _on_cmd(self, msg: Twist) -> None:
        with self._lock:
            self._command = Command(float(msg.linear.x), float(msg.angular.z))
            self.commands.append((self.sim_now, self._command.v, self._command.w))

    def _on_target(self, msg: PointStamped) -> None:
        with self._lock:
            self.targets.append((stamp_seconds(msg.header.stamp), np.array([msg.point.x, msg.point.y])))

    def _on_camera(self, msg: Bool) -> None:
        self.camera_enabled = bool(msg.data)

    # --- the sim side (main thread) ----------------------------------------------------
    def wait_for_robot(self, timeout: float) -> bool:
        """Hold sim time at 0 until a node publishes /cmd_vel and one subscribes to the
        image (or its detections); False if ``timeout`` (s, wall) passes first."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            self.clock.publish(E.clock(0.0))
            seen = (self.image.get_num_connections() + (self.compressed_image.get_num_connections()
                                                         if self.compressed_image else 0))
            if self.cmd_sub.get_num_connections() > 0 and seen > 0:
                return True
            time.sleep(0.05)
        return False

    def advance_clock(self, t: float) -> None:
        """Wait until ``t`` (sim s) is due in wall time (unless fast), then publish it."""
        if self.rate is not None:
            if self._wall0 is None:
                self._wall0 = time.monotonic() - t / self.rate
            delay = self._wall0 + t / self.rate - time.monotonic()
            if delay > 0:
                time.sleep(delay)
        self.sim_now = t
        self.clock.publish(E.clock(t))

    def on_step(self, world: World, command: Command) -> None:
        """Each control step: pace, clock, apply the newest command, odometry and TF."""
        t = world.time
        self.advance_clock(t)
        with self._lock:
            received, self._command = self._command, None
        if received is not None:
            self.robot.send(received)
        odom = world.robot.odometry()
        self.odometry.publish(E.odometry(odom.stamp, T.ODOM_FRAME, T.BASE_FRAME, odom.pose, odom.v, odom.w))
        self.tf.publish(E.tf_message(odom.stamp, [(T.ODOM_FRAME, T.BASE_FRAME,
                                                   np.array([odom.pose.x, odom.pose.y, 0.0]),
                                                   E.yaw_quaternion(odom.pose.yaw))]))
        if self._paused and t >= self.start_after:
            self._paused = False
            self.pause.publish(E.boolean(False))

    def on_capture(self, capture: Capture) -> None:
        """Ground truth of every capture."""
        t = capture.stamp
        self.people.publish(E.pose_array(t, T.WORLD_FRAME, [p.pose for p in capture.people]))
        self.truth_robot.publish(E.odometry(t, T.WORLD_FRAME, T.BASE_FRAME, capture.robot_pose,
                                            capture.robot_v, capture.robot_w))
        self.boxes.publish(E.rows_cloud(gt_box_rows(capture), T.GT_BOX_FIELDS, t, T.OPTICAL_FRAME))

    def on_frame(self, delivery: Delivery, command: Command, output: PipelineOutput | None) -> None:
        """At its arrival: the clock, then the frame and its detections (unless the
        camera is switched off; each switch is logged in ``camera_events``)."""
        frame = delivery.frame
        t_now = self.world.time
        self.advance_clock(t_now)
        detections = self.detector.detect(delivery.capture.truth)
        if self.camera_enabled != self._camera_on:
            self._camera_on = self.camera_enabled
            self.camera_events.append({"t": round(t_now, 4), "enabled": self._camera_on,
                                       "last_image_t": self._last_image_t})
        if not self._camera_on:
            return
        t, optical = frame.stamp, T.OPTICAL_FRAME
        self.image.publish(E.image(frame.image, t, optical))
        if self.compressed_image is not None:
            self.compressed_image.publish(E.compressed_image(frame.image, t, optical))
        self.info.publish(E.camera_info(frame.camera.intrinsics, t, optical))
        self.detections.publish(E.rows_cloud(T.detections_to_rows(detections), T.DETECTION_FIELDS, t, optical))
        self.published += 1
        self._last_image_t = round(t_now, 4)

    def drain(self) -> tuple[list, list]:
        """Commands and target points received since the last call."""
        with self._lock:
            commands, targets = list(self.commands), list(self.targets)
            self.commands.clear()
            self.targets.clear()
        return commands, targets

    def close(self) -> None:
        for sub in self._subs:
            sub.unregister()


class FollowerScoring(Observer):
    """What the ROS follower sent back through ``bridge``, after each frame and once
    more ``FINAL_WAIT`` s after the end: its commands (to ``commands_log``) and its
    target points, scored by ``scoring`` against every capture."""

    def __init__(self, bridge: SimRosBridge, scoring: TargetScoring, commands_log: CsvLog | None):
        self.bridge, self.scoring, self.log = bridge, scoring, commands_log
        self.received = 0

    def on_capture(self, capture: Capture) -> None:
        self.scoring.on_capture(capture)

    def on_frame(self, delivery: Delivery, command: Command, output: PipelineOutput | None) -> None:
        self.absorb()

    def on_end(self) -> None:
        time.sleep(FINAL_WAIT)  # commands and points still in flight (e.g. the follower's last zero)
        self.absorb()

    def absorb(self) -> None:
        commands, targets = self.bridge.drain()
        self.received += len(commands)
        for t, v, w in commands:
            if self.log is not None:
                self.log.write({"t": t, "v": v, "w": w})
        for t, xy in targets:
            self.scoring.on_target(t, xy)

    def close(self) -> None:
        if self.log is not None:
            self.log.close()


def run_sim_ros(scenario_name: str, out: Path | None, seconds: float | None = None, seed: int = 0,
                rate: float | None = 1.0, compressed: bool = False, wait_for_robot: float = 0.0,
                overwrite: bool = False, progress: bool = True,
                watch: Callable[[World], Observer] | None = None) -> EpisodeSummary:
    """Run the scenario as a ROS node until its end (or SIGINT/SIGTERM); ``rate`` None
    runs as fast as possible. With ``out``, writes groundtruth.csv, commands.csv,
    metrics.json and timing.json (the wall-clock figures) there. Returns what the two
    summaries hold. ``watch`` makes one more observer from the world (the live view)."""
    scenario, source, duration, world = prepare_world(scenario_name, seconds, seed)
    if out is not None:
        prepare_output(out, overwrite, OUT_FILES)
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    rospy.init_node(NODE_NAME, disable_signals=True)
    rospy.set_param("/use_sim_time", True)
    episode = Episode(world, seed, duration)
    detector = OracleDetector(scenario.detector, np.random.default_rng([seed, 0xDE7]))
    bridge = SimRosBridge(world, episode.robot, detector, rate, compressed, scenario.follow.start_after)
    metrics = FollowMetrics(follow_distance=scenario.follow.distance, names=tuple(world.names))
    follower = FollowerScoring(bridge, TargetScoring(world.target_index),
                               CsvLog(out / "commands.csv", COMMAND_COLUMNS) if out else None)
    print(f"{NODE_NAME}: ready ({scenario_name}, seed {seed}, "
          f"{'fast' if rate is None else f'{rate}x real time'})", flush=True)
    if wait_for_robot > 0 and not bridge.wait_for_robot(wait_for_robot):
        rospy.logwarn(f"{NODE_NAME}: no robot node after {wait_for_robot} s; starting anyway")
    observers = [FollowScoring(metrics, world.target_index)]
    if out is not None:
        observers.append(GroundTruthLog(out / "groundtruth.csv", world.names))
    if watch is not None:
        observers.append(watch(world))
    start = time.perf_counter()
    episode.run(observers + [bridge, follower, Progress(world, duration, progress)],
                stop=lambda: stop.is_set() or rospy.is_shutdown())
    wall = time.perf_counter() - start
    summary = {"scenario": scenario_name, "source": source, "seed": seed,
               "rate": "fast" if rate is None else rate, "interrupted": stop.is_set(),
               "sim_seconds": round(world.time, 3),
               **metrics.summary(), "frames_published": bridge.published,
               **follower.scoring.summary(bridge.published),
               "commands_received": follower.received, "camera_events": bridge.camera_events,
               "mujoco_warnings": world.warnings(), "rejected_commands": world.robot.rejected_commands}
    timing = {**wall_timing(world.time, wall), "sim_ms_per_frame": episode.robot.ms_per_frame()}
    if out is not None:
        write_json_atomic(out / "metrics.json", summary)
        write_json_atomic(out / "timing.json", timing)
    rospy.signal_shutdown("scenario finished")
    return EpisodeSummary(summary, timing)
