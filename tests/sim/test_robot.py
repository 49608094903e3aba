"""The simulated Dingo-D on a bare floor: model, base controller limits, odometry."""
from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from mpf.configio import ConfigError, Uniform, field_docs, load, resolve
from mpf.types import Command
from sim.base_controller import DingoBase, ramp, simulated_geometry
from sim.odometry import DiffDriveGeometry, WheelOdometry
from sim.robot import (
    BASE_LINK_BODY, CAMERA_LINK_BODY, CASTER_GEOM, WHEEL_GEOMS, OdometryCalibration,
    RobotConfig, StartPose, add_dingo, camera_mount,
)

RESEND_EVERY = 5  # control steps: commands re-sent at 10 Hz with the 50 Hz controller


def build(cfg: RobotConfig = RobotConfig()):
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.002
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE,
                            size=[30, 30, 0.1], contype=1, conaffinity=1)
    add_dingo(spec, cfg)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data, DingoBase(model, data, cfg)


def drive(command_at, duration: float, cfg: RobotConfig = RobotConfig()):
    """Run the 50 Hz loop; ``command_at(t)`` gives the command to send (or None).

    Returns (records dict of arrays sampled right after each control step, base, data).
    """
    model, data, base = build(cfg)
    nstep = round(1.0 / (cfg.control_rate * model.opt.timestep))
    rows = []
    for k in range(round(duration * cfg.control_rate)):
        t = data.time
        cmd = command_at(t)
        if cmd is not None and k % RESEND_EVERY == 0:
            base.command(cmd, t)
        base.control_step(t)
        pose, v, w = base.ground_truth()
        odom = base.odometry()
        assert odom.stamp == t
        rows.append((t, pose.x, pose.y, pose.yaw, v, w, base.applied_command.v,
                     base.applied_command.w, odom.pose.x, odom.pose.y, odom.pose.yaw,
                     *data.ctrl))
        mujoco.mj_step(model, data, nstep=nstep)
    assert [w.number for w in data.warning] == [0] * len(data.warning)
    names = ("t", "x", "y", "yaw", "v", "w", "cmd_v", "cmd_w", "ox", "oy", "oyaw", "ctrl_l", "ctrl_r")
    table = np.array(rows)
    return {n: table[:, i] for i, n in enumerate(names)}, base, data


def hold(cmd: Command, until: float = math.inf):
    return lambda t: cmd if t < until - 1e-9 else None


def steady_rate(rec, key: str, t0: float, t1: float) -> float:
    sel = (rec["t"] >= t0) & (rec["t"] <= t1)
    values = np.unwrap(rec[key]) if key == "yaw" else rec[key]
    return float((values[sel][-1] - values[sel][0]) / (rec["t"][sel][-1] - rec["t"][sel][0]))


@pytest.fixture(scope="module")
def straight():
    return drive(hold(Command(0.5, 0.0)), 4.0)


@pytest.fixture(scope="module")
def spin():
    return drive(hold(Command(0.0, 2.0)), 5.0)


def test_ramp_clamps_then_limits_the_step():
    assert ramp(5.0, 0.0, 1.3, 1.0, 0.02) == pytest.approx(0.02)
    assert ramp(5.0, 1.29, 1.3, 1.0, 0.02) == pytest.approx(1.3)
    assert ramp(-5.0, 0.0, 1.3, 1.0, 0.02) == pytest.approx(-0.02)
    assert ramp(0.0, 0.5, 1.3, 1.0, 0.02) == pytest.approx(0.48)
    assert ramp(0.3, 0.3, 1.3, 1.0, 0.0) == 0.3


def test_odometry_integrates_a_constant_curvature_arc_exactly():
    geometry = DiffDriveGeometry(radius=0.05, separation=0.4)
    odom = WheelOdometry(geometry, 1.0, -2.0, stamp=0.0)
    left, right = geometry.wheel_speeds(0.5, 0.8)
    for k in range(1, 101):  # 2 s at 50 Hz
        t = k * 0.02
        out = odom.update(1.0 + left * t, -2.0 + right * t, stamp=t)
    heading = 0.8 * 2.0
    radius = 0.5 / 0.8
    assert out.pose.x == pytest.approx(radius * math.sin(heading))
    assert out.pose.y == pytest.approx(radius * (1 - math.cos(heading)))
    assert out.pose.yaw == pytest.approx(heading)
    assert (out.v, out.w) == pytest.approx((0.5, 0.8))


def test_model_names_geometry_and_rest_on_wheels_and_caster():
    model, data, base = build()
    assert simulated_geometry(model) == DiffDriveGeometry(0.049, pytest.approx(0.4524))
    masses = model.body_subtreemass[model.body(BASE_LINK_BODY).id]
    assert masses == pytest.approx(10.0 + 2 * 0.111)
    for i in range(model.ngeom):
        geom = model.geom(i)
        if geom.name == "floor":
            continue
        assert geom.name.startswith("dingo/")
        visual = int(geom.group[0]) == 2
        assert (visual and geom.contype == 0 and geom.conaffinity == 0) or (
            int(geom.group[0]) == 3 and geom.contype == 1 and geom.conaffinity == 3)
    mujoco.mj_step(model, data, nstep=250)
    floor = model.geom("floor").id
    touching = {}
    for c in data.contact[:data.ncon]:
        other = c.geom2 if c.geom1 == floor else c.geom1
        assert floor in (c.geom1, c.geom2)
        touching[model.geom(other).name] = int(c.dim)
    assert set(touching) == {*WHEEL_GEOMS, CASTER_GEOM}
    assert touching[CASTER_GEOM] == 1  # frictionless: it cannot brake the robot
    assert all(touching[w] >= 3 for w in WHEEL_GEOMS)
    pose, v, w = base.ground_truth()
    assert math.hypot(pose.x, pose.y) < 1e-3 and abs(v) < 1e-3 and abs(w) < 1e-3
    assert [x.number for x in data.warning] == [0] * len(data.warning)


@pytest.mark.parametrize("height, pitch", [(0.88, 0.0), (1.2, 0.15)])
def test_camera_link_sits_on_the_riser_with_rep103_axes(height, pitch):
    cfg = RobotConfig(start=StartPose(0.0, 0.0, 0.4), camera_height=height, camera_pitch=pitch)
    model, data, _ = build(cfg)
    base, cam = model.body(BASE_LINK_BODY).id, model.body(CAMERA_LINK_BODY).id
    base_rot = data.xmat[base].reshape(3, 3)
    offset = base_rot.T @ (data.xpos[cam] - data.xpos[base])
    assert offset == pytest.approx(camera_mount(cfg).translation(), abs=1e-9)
    in_base = base_rot.T @ data.xmat[cam].reshape(3, 3)
    assert in_base == pytest.approx(camera_mount(cfg).rotation(), abs=1e-9)
    assert in_base[2, 0] == pytest.approx(-math.sin(pitch))  # positive pitch looks down


def test_held_command_travels_the_ramped_distance(straight):
    rec, _, _ = straight
    predicted = 0.5 * 0.5 / 2 + 0.5 * (4.0 - 0.5)
    travelled = math.hypot(rec["x"][-1], rec["y"][-1])
    assert travelled == pytest.approx(predicted, rel=0.03)
    assert abs(rec["y"][-1]) < 0.01 and abs(rec["yaw"][-1]) < 0.01


def test_ramp_respects_the_acceleration_limit(straight):
    rec, _, _ = straight
    dt = np.diff(rec["t"])
    assert np.all(np.abs(np.diff(rec["cmd_v"])) <= 1.0 * dt + 1e-12)
    ramping = rec["t"] < 0.5 - 1e-9
    assert rec["cmd_v"][ramping] == pytest.approx(rec["t"][ramping] * 1.0)
    # the body itself (behind its wheel servos): speed gained over any 0.2 s window
    v = rec["v"]
    assert np.max(v[10:] - v[:-10]) <= 1.05 * 1.0 * 0.2
    assert np.max(v) < 0.5 * 1.02


def test_commands_above_the_limits_are_clamped():
    rec, _, _ = drive(hold(Command(5.0, 0.0)), 2.5)
    assert rec["cmd_v"].max() == pytest.approx(1.3)
    assert steady_rate(rec, "x", 1.6, 2.5) == pytest.approx(1.3, rel=0.01)
    rec, _, _ = drive(hold(Command(0.0, -10.0)), 3.0)
    assert rec["cmd_w"].min() == pytest.approx(-4.0)
    assert steady_rate(rec, "yaw", 2.3, 3.0) == pytest.approx(-4.0, rel=0.03)


def test_command_timeout_ramps_to_a_stop():
    rec, _, _ = drive(hold(Command(0.5, 0.0), until=2.0), 3.5)
    last = 1.9  # last command sent (10 Hz, before 2.0 s)
    t = rec["t"]
    timed_out = last + 0.25
    assert np.all(rec["cmd_v"][(t >= 0.5) & (t <= timed_out + 1e-9)] > 0.5 - 1e-9)
    stopped = t[rec["cmd_v"] <= 1e-12]
    predicted = timed_out + 0.5 / 1.0
    assert stopped[stopped > last][0] == pytest.approx(predicted, abs=0.021)
    assert np.abs(rec["v"][t > predicted + 0.1]).max() < 0.01
    assert rec["v"][np.argmin(np.abs(t - (timed_out + 0.25)))] == pytest.approx(0.25, abs=0.03)


def test_odometry_matches_ground_truth_on_a_straight_run(straight):
    rec, _, _ = straight
    distance = math.hypot(rec["x"][-1], rec["y"][-1])
    error = np.hypot(rec["ox"] - rec["x"], rec["oy"] - rec["y"])
    assert error.max() < 0.02 * distance
    assert rec["ox"][-1] > 0.9 * distance


def test_odometry_drifts_plausibly_when_spinning(spin):
    rec, _, _ = spin
    true_turn = np.unwrap(rec["yaw"])[-1]
    odom_turn = np.unwrap(rec["oyaw"])[-1]
    assert true_turn > 6.0
    relative = abs(odom_turn - true_turn) / true_turn
    assert 1e-4 < relative < 0.10
    # base_link circles the axle centre (0.099 m ahead of it at the start) with little
    # drift; like diff_drive_controller, odometry integrates the axle centre and sees ~0.
    to_axle = np.hypot(rec["x"] - 0.099, rec["y"])
    assert to_axle == pytest.approx(0.099, abs=0.01)
    assert np.hypot(rec["ox"], rec["oy"]).max() < 0.01


def test_start_pose_defines_the_odom_frame():
    cfg = RobotConfig(start=StartPose(1.0, -2.0, 0.7))
    rec, base, _ = drive(hold(Command(0.4, 0.0)), 2.0, cfg)
    assert (rec["x"][0], rec["y"][0], rec["yaw"][0]) == pytest.approx((1.0, -2.0, 0.7), abs=1e-3)
    assert (rec["ox"][0], rec["oy"][0], rec["oyaw"][0]) == (0.0, 0.0, 0.0)
    forward = (rec["x"][-1] - 1.0) * math.cos(0.7) + (rec["y"][-1] + 2.0) * math.sin(0.7)
    assert rec["ox"][-1] == pytest.approx(forward, rel=0.02)
    corners = base.footprint_polygon()
    pose, _, _ = base.ground_truth()
    assert corners.mean(axis=0) == pytest.approx([pose.x, pose.y])
    sides = np.linalg.norm(np.roll(corners, -1, axis=0) - corners, axis=1)
    assert sides == pytest.approx([0.552, 0.52, 0.552, 0.52])
    heading = corners[0] - corners[1]
    assert math.atan2(heading[1], heading[0]) == pytest.approx(pose.yaw)


def test_wheel_radius_error_makes_odometry_overestimate():
    cfg = RobotConfig(odometry=OdometryCalibration(wheel_radius_error=0.05))
    rec, _, _ = drive(hold(Command(0.5, 0.0)), 3.0, cfg)
    ratio = rec["ox"][-1] / math.hypot(rec["x"][-1], rec["y"][-1])
    assert ratio == pytest.approx(1.05, rel=0.01)


@pytest.mark.parametrize("bad", [Command(math.nan, 0.3), Command(0.5, math.inf)])
def test_non_finite_commands_never_reach_the_actuators(bad):
    rec, base, _ = drive(lambda t: Command(0.5, 0.0) if t < 1.0 else bad, 2.0)
    assert np.all(np.isfinite(rec["ctrl_l"])) and np.all(np.isfinite(rec["ctrl_r"]))
    assert base.rejected_commands == 10  # sent at 10 Hz from 1.0 s until 2.0 s
    after = rec["t"] > 1.0 + 0.5 + 0.02
    assert np.all(rec["cmd_v"][after] == 0.0) and np.all(rec["cmd_w"][after] == 0.0)


def test_config_loads_from_yaml_mapping_and_resolves():
    data = {"start": {"x": {"uniform": [-1.0, 1.0]}, "yaw": 0.5}, "camera_pitch": 0.05,
            "limits": {"max_v": 1.0}, "odometry": {"wheel_separation_error": -0.02}}
    cfg = load(RobotConfig, data, "scene.yaml", "robot")
    assert isinstance(cfg.start.x, Uniform) and cfg.limits.max_w == 4.0
    resolved = resolve(cfg, np.random.default_rng(3))
    assert -1.0 <= resolved.start.x <= 1.0
    assert resolved == resolve(cfg, np.random.default_rng(3))
    with pytest.raises(ConfigError, match="robot.limits.max_v"):
        load(RobotConfig, {"limits": {"max_v": -1.0}}, "scene.yaml", "robot")
    documented = {row[0] for row in field_docs(RobotConfig)}
    names = {f"limits.{f.name}" for f in dataclasses.fields(RobotConfig().limits)}
    assert names <= documented and all(row[3] for row in field_docs(RobotConfig))
