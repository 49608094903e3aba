import math

import numpy as np
import pytest

from mpf.safety import SafetyConfig, SafetyGuard
from mpf.types import Command


def _live_guard(cfg=SafetyConfig(), now=0.0):
    guard = SafetyGuard(cfg)
    guard.image_arrived(now)
    guard.odom_arrived(now)
    return guard


def test_normal_commands_stay_within_velocity_and_acceleration_limits():
    cfg = SafetyConfig()
    guard = _live_guard(cfg)
    rng = np.random.default_rng(0)
    last, t = Command.zero(), 0.0
    for _ in range(500):
        t += 0.02
        guard.image_arrived(t)
        guard.odom_arrived(t)
        out, reason = guard.gate(t, Command(*rng.uniform(-5, 5, size=2)))
        assert reason is None
        assert abs(out.v) <= cfg.max_v and abs(out.w) <= cfg.max_w
        assert abs(out.v - last.v) <= cfg.max_acc_v * 0.02 + 1e-12
        assert abs(out.w - last.w) <= cfg.max_acc_w * 0.02 + 1e-12
        last = out


def test_ramps_up_to_a_steady_command():
    guard = _live_guard()
    t = 0.0
    for _ in range(100):
        t += 0.02
        guard.image_arrived(t)
        guard.odom_arrived(t)
        out, _ = guard.gate(t, Command(0.5, -0.3))
    assert out == Command(0.5, -0.3)


@pytest.mark.parametrize("command", [Command(math.nan, 0.0), Command(0.1, math.inf)])
def test_non_finite_commands_become_zero(command):
    guard = _live_guard()
    out, reason = guard.gate(0.01, command)
    assert out == Command.zero() and reason == "not_finite"


def test_watchdogs_and_external_stops_zero_at_once():
    cfg = SafetyConfig(image_timeout=0.25, odom_timeout=0.5)
    assert SafetyGuard(cfg).gate(0.0, Command(0.5, 0.0)) == (Command.zero(), "no_image")
    guard = _live_guard(cfg)
    t = 0.0
    for _ in range(100):                       # reach full speed
        t += 0.02
        guard.image_arrived(t)
        guard.odom_arrived(t)
        guard.gate(t, Command(0.8, 0.0))
    assert guard.gate(t, Command(0.8, 0.0), stop="e_stop") == (Command.zero(), "e_stop")
    guard.odom_arrived(t + 0.6)
    assert guard.gate(t + 0.2, Command(0.8, 0.0))[1] is None
    assert guard.gate(t + 0.26, Command(0.8, 0.0)) == (Command.zero(), "stale_image")
    guard.image_arrived(t + 0.3)
    assert guard.gate(t + 0.3, Command(0.8, 0.0))[1] is None
    assert guard.gate(t + 1.2, Command(0.8, 0.0))[1] == "stale_image"
    guard.image_arrived(t + 1.2)
    assert guard.gate(t + 1.2, Command(0.8, 0.0)) == (Command.zero(), "stale_odometry")
