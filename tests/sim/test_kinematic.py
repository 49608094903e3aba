"""The kinematic world (sim.kinematic) against the MuJoCo world, and its 2-D geometry:
same commands and scenario -> the same robot path within a few cm, the same people;
walls stop it where they stop the simulated Dingo; the visibility test's field of view,
range and occlusion; seeded state episodes bit for bit as recorded in tests/sim/data."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from mpf.camera import CameraModel
from mpf.controller.follow import FollowConfig, FollowController, TargetInBase
from mpf.types import Pose2D
from sim.gym.env import PersonFollowingEnv
from sim.gym.observations import StateNoise
from sim.gym.reward import TERMS
from sim.kinematic import KinematicWorld
from sim.kinematic.robot import robot_geometry
from sim.kinematic.visibility import TargetVisibility
from sim.scenario import load_scenario, resolve_scenario
from tests.sim import scenes

TRACK_CM = 4.0
"""Robot position agreement (cm) over 10 s of gentle driving (measured: 1.9 cm)."""


def _gentle(k: int) -> np.ndarray:
    """Command of step k (15 Hz): weaving at up to 0.9 m/s and 0.5 rad/s, with stops."""
    t = k / 15
    if k % 60 >= 45:
        return np.zeros(2, np.float32)
    return np.array([0.6 + 0.3 * math.sin(0.5 * t), 0.5 * math.sin(0.7 * t)], np.float32)


def _pair(path, **kwargs):
    envs = [PersonFollowingEnv(str(path), obs_mode="state", physics=p, **kwargs) for p in ("kinematic", "mujoco")]
    for env in envs:
        env.reset(seed=0)
    return envs


def test_same_commands_give_the_mujoco_robot_path_within_a_few_cm(tmp_path):
    people = [scenes.person("tina", 3.0, 0.0, body="cylinder",
                            path=[{"to": [8.0, 2.0], "speed": 0.8}, {"wait": 1.0}, {"to": [4.0, 4.0], "speed": 1.0}]),
              scenes.person("bo", 2.0, -2.5, body="mesh", path=[{"to": [6.0, -2.5], "speed": 1.1}])]
    kin, mj = _pair(scenes.write(tmp_path, scenes.scenario(people, duration=10.5)))
    worst = {"position": 0.0, "yaw": 0.0, "odometry": 0.0, "people": 0.0}
    for k in range(150):
        (obs_k, *_), (obs_m, *_) = kin.step(_gentle(k)), mj.step(_gentle(k))
        pk, pm = kin.world.robot.ground_truth()[0], mj.world.robot.ground_truth()[0]
        worst["position"] = max(worst["position"], math.hypot(pk.x - pm.x, pk.y - pm.y))
        worst["yaw"] = max(worst["yaw"], abs(math.remainder(pk.yaw - pm.yaw, 2 * math.pi)))
        worst["odometry"] = max(worst["odometry"], float(np.hypot(*(obs_k["odometry"][:2] - obs_m["odometry"][:2]))))
        worst["people"] = max(worst["people"], float(np.abs(np.array(kin.world.people_xy()) - mj.world.people_xy()).max()))
    assert kin.world.time == pytest.approx(mj.world.time) == pytest.approx(10.0)
    assert math.hypot(pm.x, pm.y) > 4.0  # it really drove
    assert worst["position"] < TRACK_CM / 100 and worst["odometry"] < TRACK_CM / 100
    assert worst["yaw"] < math.radians(1.0)
    assert worst["people"] < 1e-9  # same MotionModel, same tick times


def test_a_wall_stops_the_robot_where_it_stops_the_mujoco_robot(tmp_path):
    data = scenes.scenario([scenes.person("pat", 4.0, 0.0, body="cylinder")], duration=4.0,
                           robot={"start": {"x": 0.0, "y": 0.0, "yaw": math.pi / 2}})
    data["arena"] = {"type": "corridor"}
    kin, mj = _pair(scenes.write(tmp_path, data))
    touched = []
    for _ in range(45):
        (_, _, _, _, info_k), (_, _, _, _, info_m) = (env.step(np.array([0.5, 0.0], np.float32)) for env in (kin, mj))
        touched.append((info_k["touched_obstacle"], info_m["touched_obstacle"]))
    pk, pm = kin.world.robot.ground_truth()[0], mj.world.robot.ground_truth()[0]
    assert touched[-1] == (True, True) and not any(k for k, _ in touched[:10])
    assert 0.5 < pk.y < 1.25 and abs(pk.y - pm.y) < 0.02  # pressed against the wall at y = 1.25
    odometry_y = kin.world.robot.odometry().pose.x  # forward = +y: the wheels stall at the wall
    assert odometry_y == pytest.approx(pk.y, abs=0.01)


def test_robot_geometry_comes_from_the_dingo_model():
    geometry = robot_geometry(0.88, 0.0)
    assert geometry.wheels.radius == pytest.approx(0.049) and geometry.wheels.separation == pytest.approx(0.4524)
    assert geometry.axle_x == pytest.approx(0.099)
    chassis = max(geometry.prisms, key=lambda p: p.hx * p.hy)
    assert (chassis.hx, chassis.hy) == pytest.approx((0.276, 0.26))
    assert max(p.z1 for p in geometry.prisms) == pytest.approx(0.88 + 0.0145 - 0.0125)  # riser top


def _world(tmp_path, people, **extra) -> KinematicWorld:
    path = scenes.write(tmp_path, scenes.scenario(people, **extra))
    scenario, source = load_scenario(str(path))
    return KinematicWorld(resolve_scenario(scenario, 0), source, 0)


def _visibility(world: KinematicWorld) -> TargetVisibility:
    return TargetVisibility(world.scenario, world.layout, world.camera, world.target_index)


def test_field_of_view_matches_the_camera_projection(tmp_path):
    world = _world(tmp_path, [scenes.person("tina", 3.0, 0.0, body="cylinder")],
                   robot={"camera_pitch": 0.3})
    visibility = _visibility(world)
    camera: CameraModel = world.camera
    rng = np.random.default_rng(0)
    for x, y in rng.uniform(-6.0, 6.0, (300, 2)):
        uv, depth = camera.project(np.array([[x, y, camera.mount.z]]))
        projected = bool(depth[0] > 0 and 0.0 <= uv[0, 0] <= camera.intrinsics.width)
        assert visibility.in_view(Pose2D(0.0, 0.0, 0.0), [(x, y)]) == projected


def test_occlusion_by_people_and_walls_and_the_range_limit(tmp_path):
    people = [scenes.person("tina", 4.0, 0.0, body="cylinder"), scenes.person("bo", 2.0, 0.0, body="cylinder")]
    world = _world(tmp_path, people, arena={"type": "corridor"})
    visibility = _visibility(world)
    robot = Pose2D(0.0, 0.0, 0.0)
    assert not visibility.in_view(robot, [(4.0, 0.0), (2.0, 0.0)])      # bo stands in the line of sight
    assert visibility.in_view(robot, [(4.0, 0.0), (2.0, 0.35)])         # half of tina shows past bo
    assert visibility.in_view(robot, [(4.0, 0.0), (6.0, 0.0)])          # bo behind her hides nothing
    assert not visibility.in_view(robot, [(5.0, 2.0), (-3.0, 0.0)])      # behind the left wall (y = 1.25)
    # behind the corridor's first pillar; then beyond the range
    pillar = next(o for o in world.layout.obstacles if o.name == "arena/pillar_0")
    behind = (pillar.cx + 1.5, pillar.cy + 1.5 * pillar.cy / pillar.cx)
    assert not visibility.in_view(robot, [behind, (-3.0, 0.0)])
    far = _visibility(_world(tmp_path, [scenes.person("tina", 3.0, 0.0, body="cylinder")]))
    assert far.in_view(robot, [(far.range - 0.1, 0.0)]) and not far.in_view(robot, [(far.range + 0.1, 0.0)])


# ---- regression: the kinematic state episodes are the same as when the fixture was made ----

FIXTURE = Path(__file__).parent / "data" / "kinematic_episodes.npz"
"""Seeded 300-step episodes recorded from the code before its speed-up (write_fixture)."""
EPISODES = (("default", 0, "follow"), ("default", 4, "weave"), ("room_lookalike", 1, "weave"))
"""(scenario, seed, drive) of the recorded episodes."""
EPISODE_STEPS = 300
NOISE = StateNoise(position_std=0.03, velocity_std=0.05, dropout=0.1, hide_out_of_view=True)


def _row(obs: dict, info: dict, world: KinematicWorld, reward: float = 0.0, done=(False, False)) -> list[float]:
    """One step as floats: reward, done flags, reward terms, observation, info, true robot
    state and the people's positions."""
    terms = info.get("reward_terms", dict.fromkeys(TERMS, 0.0))
    pose, v, w = world.robot.ground_truth()
    return [reward, *done, *(terms[t] for t in TERMS), *obs["target"], obs["has_target"], *obs["odometry"],
            info["time"], info.get("distance", 0.0), info.get("bearing", 0.0), info["target_in_view"],
            info.get("lost_seconds", 0.0), info.get("touched_person", False), info.get("touched_obstacle", False),
            pose.x, pose.y, pose.yaw, v, w, *np.ravel(world.people_xy())]


def _weave(k: int) -> np.ndarray:
    """Command of step k (15 Hz): fast swerves that reach the walls and furniture, with stops."""
    t = k / 15
    if k % 70 >= 60:
        return np.zeros(2, np.float32)
    return np.array([1.0 + 0.3 * math.sin(0.9 * t), 1.4 * math.sin(0.45 * t)], np.float32)


def _episode(scenario: str, seed: int, drive: str, actions: np.ndarray | None = None):
    """(actions (N, 2) float32, rows (N + 1, C) float64) of one episode of the state env on
    the kinematic world; ``actions`` replays a recorded drive (else the follow or weave
    drive chooses them)."""
    env = PersonFollowingEnv(scenario, obs_mode="state", noise=NOISE, lost_limit=math.inf)
    obs, info = env.reset(seed=seed)
    controller = FollowController(FollowConfig(distance=env.world.scenario.follow.distance))
    rows, chosen = [_row(obs, info, env.world)], []
    for k in range(EPISODE_STEPS):
        if actions is not None:
            action = actions[k]
        elif drive == "weave":
            action = _weave(k)
        else:
            target = (TargetInBase(info["time"], obs["target"][:2].astype(float), obs["target"][2:].astype(float))
                      if obs["has_target"] else None)
            command = controller.step(info["time"], target)
            action = np.array([command.v, command.w], np.float32)
        chosen.append(action)
        obs, reward, terminated, truncated, info = env.step(action)
        rows.append(_row(obs, info, env.world, reward, (terminated, truncated)))
    env.close()
    return np.array(chosen, np.float32), np.array(rows, np.float64)


def write_fixture() -> None:
    """Record EPISODES into FIXTURE: ``python -m tests.sim.test_kinematic``. Only for a
    deliberate change of behaviour; a speed-up must leave the fixture as it is."""
    arrays = {}
    for scenario, seed, drive in EPISODES:
        actions, rows = _episode(scenario, seed, drive)
        arrays[f"{scenario}_{seed}_actions"], arrays[f"{scenario}_{seed}_rows"] = actions, rows
    FIXTURE.parent.mkdir(exist_ok=True)
    np.savez_compressed(FIXTURE, **arrays)


@pytest.mark.parametrize("scenario, seed, drive", EPISODES)
def test_seeded_episode_matches_the_recorded_one(scenario, seed, drive):
    recorded = np.load(FIXTURE)
    _, rows = _episode(scenario, seed, drive, recorded[f"{scenario}_{seed}_actions"])
    expected = recorded[f"{scenario}_{seed}_rows"]
    np.testing.assert_array_equal(rows, expected)
    assert rows.tobytes() == expected.tobytes()  # bit for bit, the signs of zeros included


if __name__ == "__main__":
    write_fixture()
