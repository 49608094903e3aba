"""The following controller on the latest estimates, predicted to the moment of command.

Every follower (the pipeline, the simulator's oracle and state-mode followers) keeps its
estimates here: the target (odom frame, stamped) and the other people (odom position
and velocity at their stamp). ``command(now, odom)`` predicts them to ``now`` at
constant velocity and sees them from the odometry pose ``odom``, so it can be called
between frames (at the follow loop's tick rate) as well as at them.
"""
from __future__ import annotations

import math

from mpf.controller.follow import FollowController, TargetInBase
from mpf.types import Command, Odometry, TargetEstimate

MAX_PREDICTION = 0.5
"""Longest time (s) another person's last position is extrapolated at her last velocity."""


class Steering:
    """Estimates and the controller that follows them; ``others`` maps an id to
    (stamp s, odom position (x, y) m, odom velocity (vx, vy) m/s); ``sighted`` holds odom
    points (x, y) (m) where people of the latest frame whom no track explains may stand
    (``mpf.tracker.unclaimed``), taken as standing there."""

    def __init__(self, controller: FollowController):
        self.controller = controller
        self.target: TargetEstimate | None = None
        self.others: dict[int, tuple[float, np.ndarray, np.ndarray]] = {}
        self.sighted: list[tuple[float, float]] = []

    def command(self, now: float, odom: Odometry, hold: bool = False) -> Command:
        """The controller's command at ``now`` (s); with ``hold`` zero (and the controller
        reset). Every other person ahead caps the speed as the target does."""
        if hold:
            self.controller.reset()
            return Command.zero()
        pose = odom.pose
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        others = []
        for stamp, (px, py), (vx, vy) in self.others.values():  # a few people: plain floats
            age = min(max(now - stamp, 0.0), MAX_PREDICTION)
            dx, dy = px + vx * age - pose.x, py + vy * age - pose.y
            others.append((c * dx + s * dy, c * dy - s * dx, c * vx + s * vy, c * vy - s * vx))
        for px, py in self.sighted:
            dx, dy = px - pose.x, py - pose.y
            others.append((c * dx + s * dy, c * dy - s * dx, 0.0, 0.0))
        return self.controller.step(now, target_in_base(self.target, now, odom), others)


def target_in_base(target: TargetEstimate | None, now: float, odom: Odometry) -> TargetInBase | None:
    """The target predicted to ``now`` at constant velocity, seen from the robot's
    current odometry pose (compensates the camera latency and the robot's own motion),
    stamped when she was last observed: the controller stops following a target unseen
    for longer than its ``stale_after``, however confidently her track coasts."""
    if target is None:
        return None
    pose, age = odom.pose, max(now - target.stamp, 0.0)
    (px, py), (vx, vy) = target.position.tolist(), target.velocity.tolist()
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    dx, dy = px + vx * age - pose.x, py + vy * age - pose.y
    observed = target.stamp if target.observed is None else target.observed
    return TargetInBase(observed, (c * dx + s * dy, c * dy - s * dx), (c * vx + s * vy, c * vy - s * vx))
