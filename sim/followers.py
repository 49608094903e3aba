"""The simulator's followers beside the pipeline, for ``mpf.follow_loop.FollowLoop``.

``OracleFollower`` is the perception-free upper bound, ``StateFollower`` the tuning state
mode's (noisy ground truth of the target). They have the pipeline's
``step`` / ``command`` (``mpf.follow_loop.Follower``) and its controller and steering
(``mpf.controller.steering.Steering``), fed with ground truth instead of estimates.
"""
from __future__ import annotations

import math

import numpy as np

from mpf.controller.follow import FollowConfig, FollowController
from mpf.controller.steering import Steering
from mpf.pipeline import PipelineOutput
from mpf.safety import SafetyConfig
from mpf.types import Command, Detection, Frame, Odometry, TargetEstimate
from sim.kinematic import KinematicWorld
from sim.world import World

NO_BOX = np.zeros(4)


def people_motion(world: World | KinematicWorld, now: float, skip: int) -> dict:
    """The people but ``skip`` as ``Steering.others``: index -> (``now``, world position
    (x, y) m, velocity (vx, vy) m/s)."""
    if isinstance(world, KinematicWorld):
        return {i: (now, p.motion.position, p.motion.velocity) for i, p in enumerate(world.people) if i != skip}
    return {i: (now, xy, v) for i, (xy, v) in enumerate(zip(world.people_xy().tolist(),
                                                             world.people_velocity().tolist())) if i != skip}


class OracleFollower:
    """At each delivered frame it takes the target's true world position and velocity
    at delivery time; commands predict that to now at constant velocity and see it from
    the robot's true pose. The other people's true positions now cap the speed, as the
    pipeline's tracked people do. Detections and odometry are ignored."""

    def __init__(self, world: World | KinematicWorld, cfg: FollowConfig, robot: SafetyConfig):
        self.world = world
        self.steering = Steering(FollowController(cfg, robot))

    def step(self, frame: Frame, detections: list[Detection], now: float, odom: Odometry,
             hold: bool = False, detect_ms: float | None = None) -> PipelineOutput | None:
        world = self.world
        target = world.people[world.target_index]
        pose = target.pose()
        self.steering.target = TargetEstimate(world.time, world.target_index, np.array([pose.x, pose.y]),
                                              np.asarray(target.velocity(), float), NO_BOX, None)
        return None

    def command(self, now: float, odom: Odometry, hold: bool = False) -> Command:
        world = self.world
        self.steering.others = people_motion(world, world.time, world.target_index)
        robot, v, w = world.robot.ground_truth()
        return self.steering.command(world.time, Odometry(world.time, robot, v, w), hold)


class StateFollower(OracleFollower):
    """The tuning state mode's follower: the oracle's, but the target is what the
    ``state`` observation reports (noisy, with dropouts), set by ``observe``."""

    def observe(self, obs: dict, now: float) -> None:
        """Take a state observation (``sim.gym.observations.state_observation``) at ``now`` (s)."""
        if not obs["has_target"]:
            self.steering.target = None
            return
        robot, _, _ = self.world.robot.ground_truth()
        x, y, vx, vy = obs["target"].tolist()
        c, s = math.cos(robot.yaw), math.sin(robot.yaw)
        position = np.array([robot.x + c * x - s * y, robot.y + s * x + c * y])
        velocity = np.array([c * vx - s * vy, s * vx + c * vy])
        self.steering.target = TargetEstimate(now, self.world.target_index, position, velocity, NO_BOX, None)

    def step(self, frame: Frame | None, detections: list[Detection], now: float, odom: Odometry,
             hold: bool = False, detect_ms: float | None = None) -> None:
        return None
