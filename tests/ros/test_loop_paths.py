"""The simulator's path and the robot node's path drive the one follow loop alike: the
same recorded inputs (frames, their detections, odometry, at their stamps) through
sim.runner.closed_loop and through the node's message intake give the same commands."""
import dataclasses

import numpy as np

from mpf.backends import topics
from mpf.backends.ros import convert
from mpf.backends.ros.config import RobotNodeConfig
from mpf.backends.ros.loop import RosInputs
from mpf.camera import D435I_COLOR_640x360, CameraModel, CameraMount
from mpf.follow_loop import FollowLoop
from mpf.perception.features import FeatureConfig
from mpf.pipeline import build_pipeline
from mpf.types import Detection, Frame, Odometry, Pose2D
from mpf.variants import variant_config
from sim.backend import TICK, Delivery
from sim.runner import closed_loop
from tests.ros.test_convert import cloud_msg, image_msg, info_msg, odom_msg, stamp

K = D435I_COLOR_640x360
NODE = RobotNodeConfig()
LATENCY = 0.066
SECONDS = 4.0
ROBOT_V = 0.2  # m/s, straight along x: odometry interpolates exactly between messages


def ros_time(t: float) -> float:
    """``t`` as it comes back from a ROS stamp (s)."""
    return convert.stamp_seconds(stamp(t))


def odometry(t: float) -> Odometry:
    return Odometry(ros_time(t), Pose2D(ROBOT_V * t, 0.0, 0.0), ROBOT_V, 0.0)


def recording():
    """Time-ordered events: ("odom", t), ("frame", arrival, capture, image, detections),
    ("tick", t); a person walks away ahead while the robot drives at ROBOT_V."""
    camera = CameraModel(K, CameraMount())
    rng = np.random.default_rng(3)
    events = [(k / 50, 0, ("odom", k / 50)) for k in range(int(SECONDS * 50) + 1)]
    events += [(k / NODE.rate, 2, ("tick", k / NODE.rate)) for k in range(int(SECONDS * NODE.rate) + 1)]
    for k in range(int((SECONDS - LATENCY) * 15)):
        t = k / 15
        distance = 2.5 + 0.5 * t - ROBOT_V * t
        uv, _ = camera.project(np.array([[distance, 0.275, 1.7], [distance, -0.275, 0.0]]))
        box = np.array([uv[0, 0], uv[0, 1], uv[1, 0], uv[1, 1]])
        rows = topics.detections_to_rows([Detection(box, 0.95)])  # as recorded: float32 rows
        image = rng.integers(0, 255, size=(K.height, K.width, 3), dtype=np.uint8)
        events.append((t + LATENCY, 1, ("frame", t + LATENCY, t, image, rows)))
    return [e for _, _, e in sorted(events, key=lambda e: (e[0], e[1]))]


def make_loop() -> FollowLoop:
    cfg = dataclasses.replace(variant_config("WIDTH_GRR"), features=FeatureConfig(kind="color_histogram"))
    return FollowLoop(build_pipeline(cfg, np.random.default_rng(0), NODE.safety), NODE.safety)


def node_path(events) -> list[tuple[float, float, float]]:
    loop = make_loop()
    inputs = RosInputs(NODE, loop, CameraMount(), lambda message: None)
    sent = []
    for event in events:
        if event[0] == "odom":
            t = event[1]
            inputs.on_odometry(odom_msg(x=ROBOT_V * t, y=0.0, yaw=0.0, v=ROBOT_V, w=0.0, t=t), t)
            continue
        now = event[1]
        if event[0] == "frame":
            _, _, capture, image, rows = event
            inputs.on_camera_info(info_msg(), now)
            assert inputs.on_image(image_msg(image, t=capture), now) is None
            inputs.process(inputs.on_detections(cloud_msg(rows, t=capture), now), now)
        command, _ = loop.tick(now)
        sent.append((now, command.v, command.w))
    return sent


class ReplayRobot:
    """The recording as the simulator's robot: deliveries and ticks, the latest odometry."""

    def __init__(self, events):
        self._events = iter(events)
        self._now = 0.0
        self._odom = odometry(0.0)
        self.sent = []

    def next_event(self):
        for event in self._events:
            if event[0] == "odom":
                self._odom = odometry(event[1])
                continue
            self._now = event[1]
            if event[0] == "tick":
                return TICK
            _, _, capture, image, rows = event
            frame = Frame(image, ros_time(capture), 0, CameraModel(K, CameraMount()), odometry(capture))
            return Delivery(frame, rows)  # the "capture" the detector reads: the recorded rows
        return None

    def drain_captures(self):
        return []

    def now(self):
        return self._now

    def odometry(self):
        return self._odom

    def send(self, command):
        self.sent.append((self._now, command.v, command.w))


def sim_path(events) -> list[tuple[float, float, float]]:
    robot = ReplayRobot(events)
    for _ in closed_loop(robot, make_loop(), topics.rows_to_detections, start_after=0.0):
        pass
    return robot.sent


def test_the_simulators_path_and_the_nodes_path_send_the_same_commands():
    events = recording()
    node, sim = node_path(events), sim_path(events)
    assert len(node) == len(sim) > 100
    assert max(v for _, v, _ in sim) > 0.3  # it follows
    np.testing.assert_allclose(np.array(sim), np.array(node), rtol=0, atol=1e-9)
