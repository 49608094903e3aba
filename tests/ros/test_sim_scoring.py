"""sim-ros's scoring of target points, and the mount the robot node assumes without TF."""
import math
from types import SimpleNamespace as NS

import numpy as np
import pytest

from mpf.backends.ros.config import RobotNodeConfig
from mpf.types import Pose2D
from sim.robot import RobotConfig, camera_mount
from sim.ros_bridge.scoring import TARGET_RADIUS, TargetScoring, odom_point_to_world


def capture(t, robot, odom, people):
    return NS(stamp=t, robot_pose=robot, odom=NS(pose=odom),
              people=[NS(pose=Pose2D(x, y, 0.0)) for x, y in people])


def test_odom_points_reach_the_world_through_the_true_and_the_odometry_pose():
    # the robot is at (5, 1) facing +y in the world; its odometry believes (2, 0) facing +x
    robot, odom = Pose2D(5.0, 1.0, math.pi / 2), Pose2D(2.0, 0.0, 0.0)
    assert odom_point_to_world(np.array([3.0, 0.0]), odom, robot) == pytest.approx([5.0, 2.0])
    assert odom_point_to_world(np.array([2.0, 1.0]), odom, robot) == pytest.approx([4.0, 1.0])


def test_a_point_is_correct_when_the_target_is_nearest_and_close_enough():
    s = TargetScoring(target_index=0)
    same = Pose2D(0.0, 0.0, 0.0)
    s.on_capture(capture(1.0, same, same, [(3.0, 0.0), (3.0, 1.0)]))
    s.on_capture(capture(1.1, same, same, [(3.1, 0.0), (3.1, 1.0)]))
    assert s.on_target(1.0, np.array([3.2, 0.1])) is True
    assert s.on_target(1.1, np.array([3.1, 0.8])) is False  # nearest is the other person
    assert s.on_target(1.1, np.array([3.1 - TARGET_RADIUS - 0.05, 0.0])) is False  # too far from anyone
    assert s.on_target(1.05, np.array([3.0, 0.0])) is None  # no capture at that stamp
    summary = s.summary(frames_published=4)
    assert summary["target_points"] == 3 and summary["target_points_unpaired"] == 1
    assert summary["target_correct_ratio"] == pytest.approx(1 / 3, abs=1e-4)
    assert summary["target_point_ratio"] == 0.75


def test_without_tf_the_robot_node_assumes_the_simulated_dingos_camera_mount():
    assert RobotNodeConfig().camera_mount == camera_mount(RobotConfig())
