"""The simulated colour stream: rate, latency, drops and image effects."""
import math

import numpy as np
import pytest

from mpf.camera import D435I_COLOR_640x360
from mpf.types import Command
from sim.backend import SimRobot
from sim.camera import CameraEffects, ImageEffects
from sim.scenario import load_scenario, resolve_scenario
from sim.world import World
from tests.sim import scenes


def robot_for(tmp_path, seconds=2.0, **camera) -> SimRobot:
    """A robot whose camera renders 160x90 frames: these tests time the frames, not their pixels."""
    data = scenes.scenario([scenes.person("p", 3.0, 0.0)], camera={"resolution": [160, 90], **camera})
    scenario, source = load_scenario(str(scenes.write(tmp_path, data)))
    world = World(resolve_scenario(scenario, 0), source, 0)
    return SimRobot(world, seed=0, duration=seconds)


def frames_of(robot: SimRobot):
    out = []
    while (delivery := robot.next_frame()) is not None:
        frame = delivery.frame
        out.append((robot.now(), frame))
    return out


@pytest.mark.parametrize("fps", [15, 30])
def test_frame_rate_is_independent_of_physics_and_frames_arrive_after_the_latency(tmp_path, fps):
    robot = robot_for(tmp_path, fps=fps, latency=0.1)
    frames = frames_of(robot)
    stamps = np.array([f.stamp for _, f in frames])
    assert len(frames) == pytest.approx(fps * 1.9, abs=1.5)  # frames captured by 1.9 s arrive by 2 s
    # capture times land on the 2 ms physics grid, without drift
    assert np.diff(stamps) == pytest.approx(1.0 / fps, abs=0.0021)
    assert (stamps[-1] - stamps[0]) / (len(stamps) - 1) == pytest.approx(1.0 / fps, abs=1e-4)
    delays = np.array([t - f.stamp for t, f in frames])
    assert delays == pytest.approx(0.1, abs=0.0011)
    assert [f.seq for _, f in frames] == list(range(len(frames)))


def test_frames_carry_the_odometry_of_their_capture_time(tmp_path):
    robot = robot_for(tmp_path, seconds=3.0, latency=0.2)
    moved = []
    while (delivery := robot.next_frame()) is not None:
        frame = delivery.frame
        robot.send(Command(0.6, 0.0))
        moved.append((frame.stamp, frame.odom.stamp, robot.odometry().stamp))
    capture, odom_stamp, now = np.array(moved).T
    assert np.abs(odom_stamp - capture).max() <= 0.02  # last control tick before capture
    assert (now - odom_stamp).min() > 0.15  # the frame is older than the latest odometry


def test_frame_drops_follow_the_configured_rate(tmp_path):
    robot = robot_for(tmp_path, seconds=10.0, effects={"drop_rate": 0.3})
    frames = frames_of(robot)
    captures = 150
    assert 1 - len(frames) / captures == pytest.approx(0.3, abs=0.08)
    assert len({f.seq for _, f in frames}) == len(frames)


def test_image_effects_change_the_image_as_configured():
    rng = np.random.default_rng(0)
    image = np.zeros((360, 640, 3), np.uint8)
    image[:, 300:340] = 200
    blur = ImageEffects(CameraEffects(motion_blur=True, exposure_time=0.02), D435I_COLOR_640x360, rng)
    still = blur.apply(image, 0.0, yaw_rate=0.0)
    turning = blur.apply(image, 0.1, yaw_rate=2.0)  # 2 rad/s * 20 ms * fx = 18 px smear
    assert np.array_equal(still, image)
    row = turning[180, :, 0].astype(int)
    assert (row > 20).sum() == pytest.approx(40 + 18, abs=3)
    grey = np.full_like(image, 100)
    noisy = ImageEffects(CameraEffects(noise_std=5.0), D435I_COLOR_640x360, rng).apply(grey, 0.0, 0.0)
    assert np.std(noisy.astype(float) - grey) == pytest.approx(5.0, rel=0.1)
    bright = ImageEffects(CameraEffects(gain=1.5), D435I_COLOR_640x360, rng).apply(image, 0.0, 0.0)
    assert bright[0, 320, 0] == 255 and bright[0, 0, 0] == 0
    auto = ImageEffects(CameraEffects(auto_exposure=True), D435I_COLOR_640x360, rng)
    dark = np.full((36, 64, 3), 30, np.uint8)
    means = [auto.apply(dark, t, 0.0).mean() for t in np.arange(0, 3, 1 / 15)]
    assert means[0] < 60 and means[-1] == pytest.approx(110, abs=10)
