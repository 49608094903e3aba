"""The simulator's followers beside the pipeline, for ``mpf.follow_loop.FollowLoop``.

``OracleFollower`` is the perception-free upper bound. It has the pipeline's
``step`` / ``command`` (``mpf.follow_loop.Follower``) and its controller and steering
(``mpf.controller.steering.Steering``), fed with ground truth instead of estimates.
"""
from __future__ import annotations

import numpy as np

from mpf.controller.follow import FollowConfig, FollowController
from mpf.controller.steering import Steering
from mpf.pipeline import PipelineOutput
from mpf.safety import SafetyConfig
from mpf.types import Command, Detection, Frame, Odometry, TargetEstimate
from sim.world import World

NO_BOX = np.zeros(4)


class OracleFollower:
    """At each delivered frame it takes the target's true world position and velocity
    at delivery time; commands predict that to now at constant velocity and see it from
    the robot's true pose. The other people's true positions now cap the speed, as the
    pipeline's tracked people do. Detections and odometry are ignored."""

    def __init__(self, world: World, cfg: FollowConfig, robot: SafetyConfig):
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
        if self.steering.target is None:
            hold = True
        self.steering.others = {i: (world.time, np.array([p.pose().x, p.pose().y]), np.asarray(p.velocity(), float))
                                for i, p in enumerate(world.people) if i != world.target_index}
        robot, v, w = world.robot.ground_truth()
        return self.steering.command(world.time, Odometry(world.time, robot, v, w), hold)
