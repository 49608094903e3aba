"""The oracle follower: the following controller fed the true target position.

It is the perception-free upper bound: whatever the camera sees, the controller gets
the target's ground-truth position and velocity in base_link.
"""
from __future__ import annotations

import math

import numpy as np

from mpf.controller.follow import FollowConfig, FollowController, TargetInBase
from mpf.types import Command, Pose2D
from sim.world import World


def world_to_base(robot: Pose2D, xy: np.ndarray) -> np.ndarray:
    """(N, 2) or (2,) world points -> base_link coordinates of a robot at ``robot``."""
    c, s = math.cos(robot.yaw), math.sin(robot.yaw)
    rel = np.asarray(xy, float) - [robot.x, robot.y]
    return rel @ np.array([[c, -s], [s, c]])


class OracleFollower:
    """Commands from ground truth, one call per delivered frame."""

    def __init__(self, world: World, cfg: FollowConfig | None = None):
        self.world = world
        self.controller = FollowController(cfg or FollowConfig(distance=world.scenario.follow.distance))

    def step(self) -> Command:
        world = self.world
        if world.time < world.scenario.follow.start_after:
            return Command.zero()
        robot, _, _ = world.robot.ground_truth()
        target = world.people[world.target_index]
        pose = target.pose()
        position = world_to_base(robot, np.array([pose.x, pose.y]))
        c, s = math.cos(robot.yaw), math.sin(robot.yaw)
        velocity = np.asarray(target.velocity()) @ np.array([[c, -s], [s, c]])
        return self.controller.step(world.time, TargetInBase(world.time, position, velocity))
