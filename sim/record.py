"""`mpf record`: an oracle-driven episode written as a ROS 1 bag with ground truth.

Every header stamp is sim time (s) and every message's bag time is its header stamp.
Per delivered camera frame (stamp = capture time): the JPEG image, camera_info, the
simulator's seeded oracle detections, and ground truth (people's poses, the robot's
true pose, every person's visible box). Per 50 Hz control step: wheel odometry and the
odom -> base_link transform. Once, at t = 0: the static camera transforms and the
names of the people and the target (latched).
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from mpf.backends import topics as T
from mpf.backends.bag import BagWriter
from mpf.backends.bag.writer import bag_bytes
from mpf.backends.bag import messages as M
from mpf.backends.encode import yaw_quaternion
from mpf.camera import OPTICAL_FROM_LINK
from mpf.backends.ros.config import RobotNodeConfig
from mpf.configio import ConfigError
from mpf.types import Command, Detection
from sim.backend import Capture
from sim.detector import OracleDetector
from sim.episode import prepare_world, sim_follow_loop
from sim.observers import Progress
from sim.runner import Episode, Observer
from sim.world import World

LATCHED = (T.GT_TARGET, T.GT_PEOPLE_NAMES, "/tf_static")
TF = "/tf"


def static_messages(bag: BagWriter, world: World) -> None:
    """/tf_static (base_link -> camera_link -> optical frame) and the latched names."""
    mount = world.camera.mount
    bag.write("/tf_static", M.tf_message(0.0, [
        (T.BASE_FRAME, T.CAMERA_FRAME, mount.translation(), M.matrix_quaternion(mount.rotation())),
        (T.CAMERA_FRAME, T.OPTICAL_FRAME, np.zeros(3), M.matrix_quaternion(OPTICAL_FROM_LINK.T))]), 0.0)
    bag.write(T.GT_TARGET, M.string(world.names[world.target_index]), 0.0)
    bag.write(T.GT_PEOPLE_NAMES, M.string(",".join(world.names)), 0.0)


def odometry_messages(bag: BagWriter, world: World) -> None:
    """The latest wheel odometry as /odometry/filtered and /tf odom -> base_link."""
    odom = world.robot.odometry()
    bag.write(T.ODOMETRY, M.odometry(odom.stamp, T.ODOM_FRAME, T.BASE_FRAME, odom.pose, odom.v, odom.w),
              odom.stamp)
    bag.write(TF, M.tf_message(odom.stamp, [(T.ODOM_FRAME, T.BASE_FRAME, np.array([odom.pose.x, odom.pose.y, 0.0]),
                                             yaw_quaternion(odom.pose.yaw))]), odom.stamp)


def gt_box_rows(capture: Capture) -> np.ndarray:
    """(P, 6) GT_BOX_FIELDS rows: person index, visible box (zeros if not in view), fraction."""
    rows = np.zeros((len(capture.people), len(T.GT_BOX_FIELDS)), np.float32)
    for i, person in enumerate(capture.people):
        rows[i, 0] = i
        if person.view.box is not None:
            rows[i, 1:5] = person.view.box
            rows[i, 5] = person.view.visible_fraction
    return rows


def frame_messages(bag: BagWriter, world: World, capture: Capture, detections: list[Detection],
                   quality: int) -> None:
    """Image, camera_info, detections and ground truth of one delivered frame."""
    t = capture.stamp
    bag.write(T.COMPRESSED_IMAGE, M.compressed_image(capture.image, t, T.OPTICAL_FRAME, quality), t)
    bag.write(T.CAMERA_INFO, M.camera_info(world.camera.intrinsics, t, T.OPTICAL_FRAME), t)
    bag.write(T.DETECTIONS, M.rows_cloud(T.detections_to_rows(detections), T.DETECTION_FIELDS, t,
                                         T.OPTICAL_FRAME), t)
    bag.write(T.GT_PEOPLE, M.pose_array(t, T.WORLD_FRAME, [p.pose for p in capture.people]), t)
    bag.write(T.GT_ROBOT, M.odometry(t, T.WORLD_FRAME, T.BASE_FRAME, capture.robot_pose,
                                     capture.robot_v, capture.robot_w), t)
    bag.write(T.GT_BOXES, M.rows_cloud(gt_box_rows(capture), T.GT_BOX_FIELDS, t, T.OPTICAL_FRAME), t)


class BagRecorder(Observer):
    """Writes the episode to ``bag``: odometry per control step, and per delivered
    capture its frame messages with the detections of ``detector`` (JPEG ``quality``)."""

    def __init__(self, bag: BagWriter, world: World, detector: OracleDetector, quality: int):
        self.bag, self.world, self.detector, self.quality = bag, world, detector, quality
        self.frames = 0

    def on_step(self, world: World, command: Command) -> None:
        odometry_messages(self.bag, world)

    def on_capture(self, capture: Capture) -> None:
        if capture.delivered:
            frame_messages(self.bag, self.world, capture, self.detector.detect(capture.truth), self.quality)
            self.frames += 1


def record_episode(scenario_name: str, out: Path, seconds: float | None = None, seed: int = 0,
                   jpeg_quality: int = 90, overwrite: bool = False, progress: bool = True,
                   robot_config: RobotNodeConfig = RobotNodeConfig(), bag_format: str = "ros1") -> dict:
    """Run ``scenario_name`` with the oracle follower (through the follow loop of
    ``robot_config``) and write it to the bag ``out`` in ``bag_format`` (ros1, ros2,
    mcap: mpf.backends.bag.formats); returns a summary. All validation happens before
    anything is simulated or written."""
    if not 1 <= jpeg_quality <= 100:
        raise ConfigError("--jpeg-quality", "", f"{jpeg_quality} is out of range [1, 100]")
    writer = BagWriter(out, overwrite, latched=LATCHED, fmt=bag_format)
    scenario, _, duration, world = prepare_world(scenario_name, seconds, seed)
    detector = OracleDetector(scenario.detector, np.random.default_rng([seed, 0xDE7]))
    start = time.perf_counter()
    with writer as bag:
        static_messages(bag, world)
        loop, no_detections = sim_follow_loop(world, seed, None, robot_config)
        episode = Episode(world, seed, duration, robot_config.rate, loop, no_detections, scenario.follow.start_after)
        recorder = BagRecorder(bag, world, detector, jpeg_quality)
        episode.run([recorder, Progress(world, duration, progress)])
    wall = time.perf_counter() - start
    return {"bag": str(out), "scenario": scenario_name, "seed": seed, "frames": recorder.frames,
            "sim_seconds": round(world.time, 3), "wall_seconds": round(wall, 3),
            "real_time_factor": round(world.time / wall, 3) if wall > 0 else None,
            "format": bag_format, "bytes": bag_bytes(out)}
