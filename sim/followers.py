"""What drives the simulated robot: the ground-truth oracle or the MPF pipeline.

Both ``observe`` one delivered frame at a time and give a ``command`` at any time
from what they saw last (the estimate predicted to now), so they can be ticked at the
base control rate between frames. ``step`` (observe, then command) is the per-frame
form the Gymnasium environment uses. ``GuardedDriver`` sends a follower's commands
through ``mpf.safety.SafetyGuard`` at every frame arrival and every base control tick.
"""
from __future__ import annotations

from collections import Counter

import numpy as np

from mpf.controller.follow import FollowConfig, FollowController, TargetInBase
from mpf.pipeline import Pipeline, PipelineConfig, PipelineOutput
from mpf.safety import SafetyConfig, SafetyGuard
from mpf.tracker.geometry import odom_to_base, rotation2d
from mpf.types import Command, Frame
from sim.backend import SimRobot
from sim.detector import OracleDetector
from sim.world import World


class OracleFollower:
    """The perception-free upper bound: at each delivered frame it takes the target's
    true world position and velocity at delivery time; commands predict that to now
    at constant velocity and see it from the robot's true pose. The other people's
    true positions now cap the speed, as the pipeline's tracked people do."""

    def __init__(self, world: World, cfg: FollowConfig):
        self.world = world
        self.follow_config = cfg
        self.controller = FollowController(cfg)
        self._seen: tuple[float, np.ndarray, np.ndarray] | None = None

    def observe(self, frame: Frame, hold: bool) -> None:
        target = self.world.people[self.world.target_index]
        pose = target.pose()
        self._seen = (self.world.time, np.array([pose.x, pose.y]), np.asarray(target.velocity(), float))

    def command(self, hold: bool) -> Command:
        world = self.world
        if hold or self._seen is None:
            self.controller.reset()
            return Command.zero()
        stamp, xy, velocity = self._seen
        robot, _, _ = world.robot.ground_truth()
        position = odom_to_base(xy + velocity * (world.time - stamp), robot)[0]
        others = [np.concatenate([odom_to_base(np.array([p.pose().x, p.pose().y]), robot)[0],
                                  rotation2d(robot.yaw).T @ np.asarray(p.velocity(), float)])
                  for i, p in enumerate(world.people) if i != world.target_index]
        others = np.array(others).reshape(-1, 4)
        return self.controller.step(world.time, TargetInBase(stamp, position, rotation2d(robot.yaw).T @ velocity),
                                    others)

    def step(self, frame: Frame, hold: bool) -> tuple[Command, None]:
        self.observe(frame, hold)
        return self.command(hold), None


class PipelineFollower:
    """The MPF pipeline on the delivered frames, with the simulator's oracle detector
    reading each frame's ground truth instead of its pixels. ``command`` is the
    pipeline's own controller on its latest estimates, predicted to now and seen from
    the current odometry (``mpf.pipeline.Pipeline.command``)."""

    def __init__(self, robot: SimRobot, cfg: PipelineConfig, seed: int):
        self.robot = robot
        detector = OracleDetector(robot.world.scenario.detector, np.random.default_rng([seed, 0xDE7]))
        self.pipeline = Pipeline(cfg, lambda frame: detector.detect(robot.delivered_truth),
                                 np.random.default_rng([seed, 0x9E1D]))
        self.follow_config = cfg.controller

    def observe(self, frame: Frame, hold: bool) -> PipelineOutput:
        return self.pipeline.step(frame, self.robot.now(), self.robot.odometry(), hold)

    def command(self, hold: bool) -> Command:
        return self.pipeline.command(self.robot.now(), self.robot.odometry(), hold)

    def step(self, frame: Frame, hold: bool) -> tuple[Command, PipelineOutput]:
        out = self.observe(frame, hold)
        return out.command, out


def safety_config(cfg: FollowConfig) -> SafetyConfig:
    """The gate's limits: the controller's own (default watchdog timeouts)."""
    return SafetyConfig(max_v=cfg.max_v, max_w=cfg.max_w, max_acc_v=cfg.max_acc_v, max_acc_w=cfg.max_acc_w)


class GuardedDriver:
    """Feeds a follower and sends every command through a SafetyGuard.

    ``frame`` at each delivered frame (the guard's image watchdog counts from arrival),
    ``tick`` at each base control tick (wheel odometry arrives at that rate). Both send
    the gated command and return it. ``stops`` counts zeroed sends per reason.
    """

    def __init__(self, robot: SimRobot, follower: OracleFollower | PipelineFollower, cfg: SafetyConfig):
        self.robot = robot
        self.follower = follower
        self.guard = SafetyGuard(cfg)
        self.stops: Counter[str] = Counter()

    def frame(self, frame: Frame, hold: bool) -> tuple[Command, PipelineOutput | None]:
        self.guard.image_arrived(self.robot.now())
        produced = self.follower.observe(frame, hold)
        return self._send(hold), produced

    def tick(self, hold: bool) -> Command:
        self.guard.odom_arrived(self.robot.now())
        return self._send(hold)

    def _send(self, hold: bool) -> Command:
        now = self.robot.now()
        command, reason = self.guard.gate(now, self.follower.command(hold))
        if reason is not None:
            self.stops[reason] += 1
        self.robot.send(command)
        return command
