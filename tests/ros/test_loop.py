"""The robot node's message intake and follow loop without ROS: frame assembly, stamp
matching, watchdogs, e-stop and pause, bad input, and the real pipeline driven through it."""
import dataclasses
import math

import numpy as np
import pytest

from mpf.backends import topics
from mpf.backends.ros.config import RobotNodeConfig
from mpf.backends.ros.debug_image import draw_debug
from mpf.backends.ros.loop import Job, JobSlot, OdometryBuffer, RosInputs
from mpf.camera import D435I_COLOR_640x360, CameraModel, CameraMount
from mpf.perception.features import FeatureConfig
from mpf.follow_loop import FollowLoop
from mpf.pipeline import PipelineOutput, build_pipeline
from mpf.types import Command, Detection, Odometry, Pose2D
from mpf.variants import variant_config
from tests.ros.test_convert import cloud_msg, image_msg, info_msg, odom_msg

K = D435I_COLOR_640x360
IMAGE = np.zeros((K.height, K.width, 3), np.uint8)
WANTED = Command(0.5, 0.2)


class FakePipeline:
    """Records each step; commands WANTED unless held."""

    def __init__(self):
        self.steps = []

    def step(self, frame, detections, now, odom, hold=False, detect_ms=None):
        self.steps.append((frame, now, odom, hold, detections))
        return PipelineOutput(frame.stamp, Command.zero() if hold else WANTED)

    def command(self, now, odom, hold=False):
        return Command.zero() if hold else WANTED


class NodeLoop(RosInputs):
    """The node's two objects as one: message intake, and the follow loop's e-stop,
    pause, shutdown and tick."""

    def __getattr__(self, name):
        return getattr(self.loop, name)


def make_loop(external=False, pipeline=None, **cfg):
    warnings = []
    pipeline = pipeline or FakePipeline()
    node = RobotNodeConfig(**cfg)
    loop = NodeLoop(node, FollowLoop(pipeline, node.safety), CameraMount(), warnings.append,
                    None if external else (lambda image: []))
    return loop, pipeline, warnings


def feed(loop, t, detections=None, external=False):
    """camera_info, odometry and an image at time t (s); returns the command of a tick at t."""
    loop.on_camera_info(info_msg(), t)
    loop.on_odometry(odom_msg(t=t, x=t, y=0.0, yaw=0.0), t)
    job = loop.on_image(image_msg(IMAGE, t=t), t)
    if external:
        assert job is None  # waits for its detections
        job = loop.on_detections(cloud_msg(topics.detections_to_rows(detections or []), t=t), t)
    if job is not None:
        loop.process(job, t)
    return loop.tick(t)


def test_nothing_moves_before_camera_info_and_the_rejections_are_throttled():
    loop, pipeline, warnings = make_loop()
    for i in range(20):
        t = 0.05 * i
        loop.on_odometry(odom_msg(t=t), t)
        assert loop.on_image(image_msg(IMAGE, t=t), t) is None
        assert loop.tick(t) == (Command.zero(), "no_image")
    assert pipeline.steps == []
    assert len(warnings) == 1 and "camera_info" in warnings[0]
    assert loop.rejections.counts["image"] == 20


def test_a_complete_frame_reaches_the_pipeline_with_its_camera_and_odometry_at_its_stamp():
    loop, pipeline, _ = make_loop()
    loop.on_camera_info(info_msg(), 0.0)
    loop.on_odometry(odom_msg(t=1.0, x=1.0, yaw=0.0), 1.0)
    loop.on_odometry(odom_msg(t=1.1, x=2.0, yaw=0.2), 1.1)
    job = loop.on_image(image_msg(IMAGE, t=1.05), 1.12)
    loop.process(job, 1.13)
    frame, now, odom, hold, _ = pipeline.steps[0]
    assert frame.camera == CameraModel(K, CameraMount()) and frame.stamp == pytest.approx(1.05)
    assert (frame.odom.pose.x, frame.odom.pose.yaw) == pytest.approx((1.5, 0.1))
    assert odom.pose.x == 2.0 and now == 1.13 and not hold
    assert loop.tick(1.14) == (Command.zero(), None)  # the acceleration ramp starts from rest
    command, reason = loop.tick(1.16)
    assert reason is None and 0 < command.v <= WANTED.v and 0 < command.w <= WANTED.w


@pytest.mark.parametrize("detections_first", [False, True])
def test_external_detections_are_matched_to_the_image_by_stamp(detections_first):
    loop, pipeline, _ = make_loop(external=True)
    loop.on_camera_info(info_msg(), 0.0)
    loop.on_odometry(odom_msg(t=1.0), 1.0)
    det = Detection(np.array([100.0, 50.0, 160.0, 300.0]), 0.9)
    rows = topics.detections_to_rows([det])
    other = loop.on_detections(cloud_msg(np.zeros((0, 14)), t=0.9), 1.0)  # an unmatched older one
    assert other is None
    if detections_first:
        assert loop.on_detections(cloud_msg(rows, t=1.0), 1.0) is None
        job = loop.on_image(image_msg(IMAGE, t=1.0), 1.01)
    else:
        assert loop.on_image(image_msg(IMAGE, t=1.0), 1.0) is None
        assert loop.on_detections(cloud_msg(rows, t=1.0 + 1e-6), 1.0) is None  # another stamp
        job = loop.on_detections(cloud_msg(rows, t=1.0), 1.01)
    loop.process(job, 1.02)
    seen = pipeline.steps[0][4]
    assert len(seen) == 1 and np.allclose(seen[0].box, det.box)


def test_unmatched_messages_are_kept_up_to_the_sync_queue():
    loop, _, _ = make_loop(external=True, sync_queue=3)
    loop.on_camera_info(info_msg(), 0.0)
    loop.on_odometry(odom_msg(t=1.0), 1.0)
    for i in range(5):
        assert loop.on_image(image_msg(IMAGE, t=1.0 + i / 15), 1.0) is None
    assert loop.on_detections(cloud_msg(np.zeros((0, 14)), t=1.0), 1.4) is None  # dropped long ago
    assert loop.on_detections(cloud_msg(np.zeros((0, 14)), t=1.0 + 4 / 15), 1.4) is not None


def test_the_image_watchdog_stops_the_robot_when_frames_stop_or_turn_bad():
    loop, _, warnings = make_loop()
    t = 0.0
    for _ in range(10):
        t += 1 / 15
        command, reason = feed(loop, t)
    assert reason is None and command != Command.zero()
    # frames keep coming but are the wrong size: they do not feed the watchdog
    small = np.zeros((100, 200, 3), np.uint8)
    for _ in range(5):
        t += 1 / 15
        loop.on_odometry(odom_msg(t=t), t)
        assert loop.on_image(image_msg(small, t=t), t) is None
    assert loop.tick(t) == (Command.zero(), "stale_image")
    assert any("differs from camera_info" in w for w in warnings)
    command, reason = feed(loop, t + 0.01)  # a good frame again: moving, ramped from zero
    assert reason is None and 0 < command.v < WANTED.v


def test_a_bad_camera_info_stops_frames_until_a_good_one_comes():
    loop, pipeline, _ = make_loop()
    feed(loop, 0.0)
    loop.on_camera_info(info_msg(K=[0.0] * 9), 0.05)
    loop.on_odometry(odom_msg(t=0.06), 0.06)
    assert loop.on_image(image_msg(IMAGE, t=0.06), 0.06) is None
    assert loop.tick(0.3)[1] == "stale_image"
    feed(loop, 0.31)
    assert len(pipeline.steps) == 2 and loop.tick(0.32)[1] is None


def test_non_finite_odometry_is_rejected_and_stale_odometry_stops_the_robot():
    loop, _, warnings = make_loop()
    feed(loop, 0.0)
    for i in range(1, 10):
        t = 0.066 * i
        loop.on_odometry(odom_msg(t=t, x=math.nan), t)
        loop.process(loop.on_image(image_msg(IMAGE, t=t), t), t)
    assert loop.tick(0.6) == (Command.zero(), "stale_odometry")
    assert loop.rejections.counts["odometry"] == 9 and any("not finite" in w for w in warnings)


def test_e_stop_and_pause_stop_the_robot_and_hold_the_pipeline():
    loop, pipeline, _ = make_loop()
    assert feed(loop, 0.0)[1] is None
    loop.on_e_stop(True)
    assert feed(loop, 0.05) == (Command.zero(), "e_stop")
    assert pipeline.steps[-1][3]  # held: perception runs, command zero
    loop.on_e_stop(False)
    loop.on_pause(True)
    assert feed(loop, 0.1) == (Command.zero(), "paused")
    loop.on_pause(False)
    command, reason = feed(loop, 0.15)
    assert reason is None and command != Command.zero()
    loop.shutdown()
    assert loop.tick(0.16) == (Command.zero(), "shutdown")


def test_odometry_buffer_interpolates_and_holds_its_ends():
    buf = OdometryBuffer(size=3)
    assert buf.at(1.0) is None
    for t, yaw in [(1.0, 3.1), (1.1, -3.1), (1.2, -3.0)]:
        buf.add(Odometry(t, Pose2D(10 * t, 0.0, yaw), 0.0, 0.0))
    mid = buf.at(1.05)
    assert mid.pose.x == pytest.approx(10.5) and abs(mid.pose.yaw) == pytest.approx(math.pi, abs=1e-3)
    assert buf.at(0.5).pose.x == 10.0 and buf.at(9.0).pose.x == 12.0
    buf.add(Odometry(1.3, Pose2D(13.0, 0.0, 0.0), 0.0, 0.0))
    assert buf.at(1.0).pose.x == 11.0  # the oldest fell out
    buf.add(Odometry(0.2, Pose2D(2.0, 0.0, 0.0), 0.0, 0.0))  # clock jumped back: restart
    assert buf.latest.stamp == 0.2 and buf.at(5.0).pose.x == 2.0


def test_the_real_pipeline_follows_a_person_walking_ahead_through_the_loop():
    cfg = dataclasses.replace(variant_config("WIDTH_GRR"), features=FeatureConfig(kind="color_histogram"))
    pipeline = build_pipeline(cfg, np.random.default_rng(0), RobotNodeConfig().safety)
    loop, _, _ = make_loop(external=True, pipeline=pipeline)
    camera = CameraModel(K, CameraMount())
    rng = np.random.default_rng(1)
    image = rng.integers(0, 255, size=(K.height, K.width, 3), dtype=np.uint8)
    commands = []
    for i in range(60):
        t = i / 15
        distance = 3.0 + 0.5 * t  # she walks away at 0.5 m/s; the robot stands (odometry at 0)
        uv, _ = camera.project(np.array([[distance, 0.275, 1.7], [distance, -0.275, 0.0]]))
        box = np.array([uv[0, 0], uv[0, 1], uv[1, 0], uv[1, 1]])
        loop.on_camera_info(info_msg(), t)
        loop.on_odometry(odom_msg(t=t, x=0.0, y=0.0, yaw=0.0, v=0.0, w=0.0), t)
        assert loop.on_image(image_msg(image, t=t), t) is None
        job = loop.on_detections(cloud_msg(topics.detections_to_rows([Detection(box, 0.95)]), t=t), t)
        out = loop.process(job, t)
        commands.append(loop.tick(t))
    assert out.target is not None and out.target.position[0] == pytest.approx(distance, rel=0.1)
    command, reason = commands[-1]
    assert reason is None and command.v > 0.3 and abs(command.w) < 0.1
    overlay = draw_debug(image, out)  # the target's box is drawn thick and white
    u0, v0, u1, v1 = (int(round(float(c))) for c in out.target.box)
    assert (overlay[(v0 + v1) // 2, u0] == 255).all() and overlay.shape == image.shape


def test_the_job_slot_hands_over_only_the_newest_frame():
    import threading

    slot = JobSlot()
    assert slot.take(0.0) is None
    jobs = [Job(None, None, float(i)) for i in range(3)]
    for job in jobs:
        slot.put(job)
    slot.put(None)
    assert slot.take(0.0) is jobs[2] and slot.replaced == 2 and slot.take(0.0) is None
    got = []
    waiter = threading.Thread(target=lambda: got.append(slot.take(5.0)))
    waiter.start()
    slot.put(jobs[0])
    waiter.join(5.0)
    assert got == [jobs[0]]
