"""What drives the simulated robot: the ground-truth oracle or the MPF pipeline.

Both take one delivered frame at a time (and whether the robot must hold still) and
return a command with what they produced for the logs (None for the oracle, the
PipelineOutput for the pipeline).
"""
from __future__ import annotations

import numpy as np

from mpf.controller.follow import FollowConfig, FollowController, TargetInBase
from mpf.pipeline import Pipeline, PipelineConfig, PipelineOutput
from mpf.types import Command, Frame
from sim.backend import SimRobot
from sim.detector import OracleDetector
from sim.world import World


class OracleFollower:
    """The perception-free upper bound: the controller gets the target's true position
    and velocity in base_link at delivery time, whatever the camera sees."""

    def __init__(self, world: World, cfg: FollowConfig):
        self.world = world
        self.controller = FollowController(cfg)

    def step(self, frame: Frame, hold: bool) -> tuple[Command, None]:
        world = self.world
        if hold:
            self.controller.reset()
            return Command.zero(), None
        position, velocity = world.target_in_base()
        return self.controller.step(world.time, TargetInBase(world.time, position, velocity)), None


class PipelineFollower:
    """The MPF pipeline on the delivered frames, with the simulator's oracle detector
    reading each frame's ground truth instead of its pixels."""

    def __init__(self, robot: SimRobot, cfg: PipelineConfig, seed: int):
        self.robot = robot
        detector = OracleDetector(robot.world.scenario.detector, np.random.default_rng([seed, 0xDE7]))
        self.pipeline = Pipeline(cfg, lambda frame: detector.detect(robot.delivered_truth),
                                 np.random.default_rng([seed, 0x9E1D]))

    def step(self, frame: Frame, hold: bool) -> tuple[Command, PipelineOutput]:
        out = self.pipeline.step(frame, self.robot.now(), self.robot.odometry(), hold)
        return out.command, out
