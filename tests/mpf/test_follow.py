import dataclasses
import math

import numpy as np
import pytest

from mpf.controller.follow import FollowConfig, FollowController, TargetInBase
from mpf.controller.pid import Pid, PidGains
from mpf.safety import SafetyConfig


def run(controller, targets, dt=0.05):
    out = []
    for i, target in enumerate(targets):
        out.append(controller.step(i * dt, target(i * dt) if target else None))
    return out


def test_pid_integral_is_clamped():
    pid = Pid(PidGains(kp=0.0, ki=1.0, i_clamp=0.2))
    for _ in range(100):
        value = pid.step(1.0, 0.1)
    assert value == pytest.approx(0.2)


def test_drives_toward_a_far_target_and_turns_toward_it():
    ctl = FollowController(FollowConfig())
    cmds = run(ctl, [lambda t: TargetInBase(t, np.array([3.0, 0.5]))] * 60)
    assert cmds[-1].v > 0.5 and cmds[-1].w > 0.0


def test_commands_respect_velocity_and_acceleration_limits():
    cfg = FollowConfig(max_v=0.8, max_w=1.0, max_acc_v=1.0, max_acc_w=2.0)
    ctl = FollowController(cfg)
    cmds = run(ctl, [lambda t: TargetInBase(t, np.array([8.0, 4.0]), np.array([3.0, 0.0]))] * 100)
    v = np.array([c.v for c in cmds]); w = np.array([c.w for c in cmds])
    assert v.max() <= 0.8 + 1e-9 and np.abs(w).max() <= 1.0 + 1e-9
    assert np.abs(np.diff(v)).max() <= 1.0 * 0.05 + 1e-9
    assert np.abs(np.diff(w)).max() <= 2.0 * 0.05 + 1e-9


def test_no_forward_motion_when_target_is_beside_or_too_close():
    ctl = FollowController(FollowConfig())
    beside = run(ctl, [lambda t: TargetInBase(t, np.array([0.5, 2.0]))] * 40)
    assert all(c.v == 0.0 for c in beside)
    ctl.reset()
    close = run(ctl, [lambda t: TargetInBase(t, np.array([0.6, 0.0]))] * 40)
    assert all(c.v == 0.0 for c in close)


def test_stale_estimate_ramps_to_zero():
    ctl = FollowController(FollowConfig(stale_after=0.5))
    fresh = run(ctl, [lambda t: TargetInBase(t, np.array([3.0, 0.0]))] * 40)
    assert fresh[-1].v > 0.5
    frozen = TargetInBase(1.95, np.array([3.0, 0.0]))
    later = [ctl.step(2.0 + 0.05 * i, frozen) for i in range(40)]
    stale_from = next(i for i in range(40) if 2.0 + 0.05 * i - 1.95 > 0.5)
    assert later[stale_from].v < later[stale_from - 1].v
    assert later[-1] .v == 0.0 and later[-1].w == 0.0


def test_lost_policy_turns_toward_last_bearing_then_stops():
    cfg = FollowConfig(lost_policy="turn_to_last", lost_turn_time=1.0, lost_turn_rate=0.5)
    ctl = FollowController(cfg)
    ctl.step(0.0, TargetInBase(0.0, np.array([2.0, -1.0])))
    turning = [ctl.step(0.05 * i, None) for i in range(1, 15)]
    assert turning[-1].w == pytest.approx(-0.5)
    stopped = [ctl.step(1.0 + 0.05 * i, None) for i in range(1, 30)]
    assert stopped[-1].w == 0.0


def test_non_finite_estimates_never_produce_non_finite_commands():
    ctl = FollowController(FollowConfig())
    cmds = run(ctl, [lambda t: TargetInBase(t, np.array([math.nan, 0.0]))] * 5)
    assert all(math.isfinite(c.v) and math.isfinite(c.w) for c in cmds)


def _cruise(controller, others, t_end=3.0, dt=0.02):
    """Drive toward a far target for ``t_end`` s; the last command."""
    cmd, t = None, 0.0
    while t < t_end:
        t += dt
        cmd = controller.step(t, TargetInBase(t, np.array([6.0, 0.0]), np.array([0.8, 0.0])), others)
    return cmd


def test_another_person_ahead_caps_speed_like_the_target_does():
    cfg = FollowConfig(range_margin=0.0, others_range_margin=0.0)
    free = _cruise(FollowController(cfg), None)
    assert free.v == pytest.approx(ROBOT.max_v)
    standing = np.array([[0.8, 0.3, 0.0, 0.0]])            # in the lane, 0.8 m ahead
    capped = _cruise(FollowController(cfg), standing)
    assert capped.v == pytest.approx(math.sqrt(2 * ROBOT.max_acc_v * (0.8 - cfg.stop_distance)), rel=1e-6)
    beside = np.array([[0.8, 0.8, 0.0, 0.0]])              # outside the clearance, standing
    assert _cruise(FollowController(cfg), beside).v == pytest.approx(ROBOT.max_v)
    behind = np.array([[-0.8, 0.0, 0.0, 0.0]])
    assert _cruise(FollowController(cfg), behind).v == pytest.approx(ROBOT.max_v)


def test_people_walking_into_the_lane_or_toward_the_robot_brake_earlier():
    cfg = FollowConfig(range_margin=0.0, others_range_margin=0.0)
    crossing = np.array([[0.9, 0.9, 0.0, -0.8]])           # beside now, in the lane within lookahead
    assert _cruise(FollowController(cfg), crossing).v == pytest.approx(
        math.sqrt(2 * ROBOT.max_acc_v * (0.9 - cfg.stop_distance)), rel=1e-6)
    still = _cruise(FollowController(cfg), np.array([[1.5, 0.0, 0.0, 0.0]])).v
    coming = _cruise(FollowController(cfg), np.array([[1.5, 0.0, -1.0, 0.0]])).v
    gap = 1.5 - cfg.stop_distance
    assert coming == pytest.approx(math.sqrt(1.0 + 2 * ROBOT.max_acc_v * gap) - 1.0, rel=1e-6)
    assert coming < still


def test_a_target_walking_back_toward_the_robot_brakes_it_as_another_person_would():
    cfg = FollowConfig(range_margin=0.0, feedforward=0.0, distance=0.3, distance_pid=PidGains(kp=20.0))

    def settle(velocity):
        controller, cmd = FollowController(cfg), None
        for k in range(1, 151):
            cmd = controller.step(k * 0.02, TargetInBase(k * 0.02, np.array([0.9, 0.0]), velocity))
        return cmd.v
    gap = 0.9 - cfg.stop_distance
    assert settle(np.array([0.0, 0.0])) == pytest.approx(math.sqrt(2 * ROBOT.max_acc_v * gap), rel=1e-6)
    assert settle(np.array([-1.0, 0.0])) == pytest.approx(
        math.sqrt(1.0 + 2 * ROBOT.max_acc_v * gap) - 1.0, rel=1e-6)
    assert settle(np.array([1.0, 0.0])) == settle(np.array([0.0, 0.0]))  # walking away: no closing


def test_an_older_estimate_brakes_earlier_by_the_distance_driven_before_it_is_seen():
    cfg, age, dt = FollowConfig(range_margin=0.0, others_range_margin=0.0), 0.2, 0.02
    controller, t, cmd = FollowController(cfg), 0.0, None
    standing = np.array([[0.8, 0.3, 0.0, 0.0]])
    while t < 3.0:
        t += dt
        cmd = controller.step(t, TargetInBase(t - age, np.array([6.0, 0.0]), np.array([0.8, 0.0])), standing)
    a, gap = ROBOT.max_acc_v, 0.8 - cfg.stop_distance
    assert cmd.v * age + cmd.v ** 2 / (2 * a) == pytest.approx(gap, rel=1e-6)  # stops in time, no sooner
    assert cmd.v < math.sqrt(2 * a * gap)


ROBOT = SafetyConfig()


def test_the_stopping_caps_take_people_their_range_margin_nearer_than_estimated():
    trusting = FollowConfig(range_margin=0.0, others_range_margin=0.0)
    wary_of_others = dataclasses.replace(trusting, others_range_margin=0.33)
    ahead = np.array([[0.8 * 1.33, 0.0, 0.0, 0.0]])
    assert _cruise(FollowController(wary_of_others), ahead).v == pytest.approx(
        _cruise(FollowController(trusting), np.array([[0.8, 0.0, 0.0, 0.0]])).v, rel=1e-6)
    assert _cruise(FollowController(wary_of_others), ahead).v < _cruise(FollowController(trusting), ahead).v

    def settle(cfg, x):  # the target alone, standing x m ahead
        controller, cmd = FollowController(dataclasses.replace(cfg, feedforward=0.0, distance=0.3,
                                                               distance_pid=PidGains(kp=20.0))), None
        for k in range(1, 151):
            cmd = controller.step(k * 0.02, TargetInBase(k * 0.02, np.array([x, 0.0]), np.zeros(2)))
        return cmd.v
    wary_of_her = dataclasses.replace(trusting, range_margin=1.1)
    assert settle(wary_of_her, 0.9 * 2.1) == pytest.approx(settle(trusting, 0.9), rel=1e-6)
    assert settle(wary_of_her, 1.3) == 0.0  # 1.3 / 2.1 m is inside stop_distance
    assert settle(wary_of_others, 0.9) == settle(trusting, 0.9)  # the others' margin leaves her cap alone
    # by default only the other people are taken side-on near: 2.1x nearer than estimated
    default = FollowConfig()
    assert (default.range_margin, default.others_range_margin) == (0.0, 1.1)
    assert _cruise(FollowController(default), np.array([[0.8 * 2.1, 0.0, 0.0, 0.0]])).v == pytest.approx(
        _cruise(FollowController(trusting), np.array([[0.8, 0.0, 0.0, 0.0]])).v, rel=1e-6)


def test_the_robots_limits_bound_the_controllers_own_caps():
    """max_v 1.2 in a pipeline config cannot drive faster than the robot's 0.8 (the gate's)."""
    ctl = FollowController(FollowConfig(max_v=1.2, max_w=0.5), SafetyConfig(max_v=0.8, max_acc_v=0.5))
    assert (ctl.limits.max_v, ctl.limits.max_w, ctl.limits.max_acc_v) == (0.8, 0.5, 0.5)
    cmds = run(ctl, [lambda t: TargetInBase(t, np.array([8.0, 0.0]), np.array([2.0, 0.0]))] * 200)
    assert max(c.v for c in cmds) == pytest.approx(0.8)


def test_a_coasting_target_is_followed_only_until_she_was_unseen_for_stale_after():
    from mpf.controller.steering import Steering
    from mpf.types import Odometry, Pose2D, TargetEstimate

    steering = Steering(FollowController(FollowConfig(stale_after=0.5)))
    odom = Odometry(0.0, Pose2D(0.0, 0.0, 0.0), 0.0, 0.0)
    walking_off = np.array([1.0, 0.0])
    commands = []
    for i in range(40):  # 2 s at 20 Hz; she is seen for the first 0.5 s, then her track coasts
        t = i * 0.05
        seen = min(t, 0.5)
        steering.target = TargetEstimate(t, 1, np.array([3.0, 0.0]) + walking_off * t, walking_off,
                                         np.zeros(4), 0.9, observed=seen)
        commands.append(steering.command(t, odom).v)
    assert max(commands[:20]) > 0.3  # followed while seen and for 0.5 s of coasting
    assert commands[-1] == 0.0  # then stopped, though the track still "walks off" at 1 m/s
    assert all(b <= a + 1e-12 for a, b in zip(commands[21:], commands[22:]))  # braking only
