"""The Gymnasium env: API conformance, determinism, reward terms, errors, actions, vector envs."""
import dataclasses

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import sim.gym
from mpf.variants import variant_config
from sim.gym.env import PersonFollowingEnv
from sim.gym.observations import StateNoise
from sim.gym.reward import TERMS
from sim.scenario import builtin_names
from tests.sim import scenes

ID = sim.gym.ENV_ID


@pytest.fixture
def walk_scene(tmp_path):
    """4 s in the open: a walking target and a bystander, with random start pose, walking
    speed and lighting; camera and base limits set off their defaults."""
    data = scenes.scenario(
        [scenes.person("tina", 2.0, 0.0, body="cylinder", speed_scale={"uniform": [0.8, 1.2]},
                       path=[{"to": [5.0, 1.0], "speed": 0.8}]),
         scenes.person("bo", 3.0, -1.5, body="cylinder")],
        duration=4.0,
        robot={"start": {"x": {"uniform": [-0.3, 0.3]}, "yaw": {"uniform": [-0.2, 0.2]}},
               "limits": {"max_v": 0.9, "max_w": 2.5}},
        camera={"resolution": [320, 180]})
    data["arena"]["lighting"] = {"intensity": {"uniform": [0.8, 1.2]}}
    return str(scenes.write(tmp_path, data))


def cheap_pipeline():
    cfg = variant_config("WIDTH_GRR")
    return dataclasses.replace(cfg, features=dataclasses.replace(cfg.features, kind="color_histogram"))


def rollout(env, seed, steps, actions_seed=7):
    """(observations, rewards) of ``steps`` seeded random actions after reset(seed)."""
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(actions_seed)
    observations, rewards = [obs], []
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        observations.append(obs)
        rewards.append(reward)
        assert not (terminated or truncated)
    return observations, rewards


def same(a, b) -> bool:
    """Bit-for-bit equality of two observation dicts."""
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) and np.asarray(a[k]).dtype == np.asarray(b[k]).dtype
                                        for k in a)


@pytest.mark.parametrize("obs_mode", ["state", "image", "pipeline"])
def test_check_env_passes_in_every_obs_mode(walk_scene, obs_mode):
    kwargs = {"pipeline": cheap_pipeline()} if obs_mode == "pipeline" else {}
    # view_port 0: check_env re-makes the env in "human" mode, whose live view then takes a free
    # port (two test workers must not both bind the default 8765)
    env = gym.make(ID, scenario=walk_scene, obs_mode=obs_mode, render_mode="rgb_array", duration=1.0,
                   view_port=0, **kwargs)
    assert env.unwrapped.physics == "mujoco"
    check_env(env.unwrapped)
    obs, _ = env.reset(seed=0)
    assert obs in env.observation_space
    image = env.render()
    assert image.shape == (180, 320, 3) and image.dtype == np.uint8 and image.std() > 5.0
    env.close()


def test_check_env_passes_with_kinematic_physics_the_state_default(walk_scene):
    env = gym.make(ID, scenario=walk_scene, obs_mode="state", duration=1.0)
    assert env.unwrapped.physics == "kinematic"
    check_env(env.unwrapped)
    obs, _ = env.reset(seed=0)
    assert obs in env.observation_space
    env.close()
    with pytest.raises(gym.error.Error, match="physics 'kinematic' renders nothing"):
        PersonFollowingEnv(walk_scene, obs_mode="image", physics="kinematic")
    with pytest.raises(gym.error.Error, match="physics 'kinematic' renders nothing"):
        PersonFollowingEnv(walk_scene, obs_mode="state", physics="kinematic", render_mode="rgb_array")
    with pytest.raises(gym.error.Error, match="allowed: kinematic, mujoco"):
        PersonFollowingEnv(walk_scene, physics="bullet")


def test_same_seed_same_episode_other_seed_differs_state(walk_scene):
    noise = StateNoise(position_std=0.05, velocity_std=0.05, dropout=0.2)
    env = gym.make(ID, scenario=walk_scene, obs_mode="state", noise=noise)
    first = rollout(env, 11, 50)
    second = rollout(env, 11, 50)
    other = rollout(env, 12, 50)
    env.close()
    assert all(same(a, b) for a, b in zip(first[0], second[0]))
    assert first[1] == second[1]
    assert not same(first[0][0], other[0][0])  # random start pose / speed differ
    has_target = [o["has_target"] for o in first[0]]
    assert 0 < sum(has_target) < len(has_target)  # dropouts happen, not always


def test_same_seed_same_episode_image(walk_scene):
    env = gym.make(ID, scenario=walk_scene, obs_mode="image")
    first = rollout(env, 5, 8)
    second = rollout(env, 5, 8)
    other, _ = env.reset(seed=6)
    env.close()
    assert all(same(a, b) for a, b in zip(first[0], second[0]))
    assert first[1] == second[1]
    assert not np.array_equal(first[0][0]["image"], other["image"])  # pose and lighting differ


def test_rendering_in_state_mode_does_not_change_the_episode(walk_scene):
    env = gym.make(ID, scenario=walk_scene, obs_mode="state", render_mode="rgb_array")
    plain = rollout(env, 3, 10)
    env.reset(seed=3)
    env.action_space.seed(7)
    rendered = [env.reset(seed=3)[0]]
    for _ in range(10):
        rendered.append(env.step(env.action_space.sample())[0])
        env.render()
    env.close()
    env.close()  # closing twice is allowed
    assert all(same(a, b) for a, b in zip(plain[0], rendered))


def test_state_mode_renders_the_limbs_where_the_gait_has_them(tmp_path):
    """The state mode poses only the physics' bodies while stepping; render() poses the
    limbs first, so the image is the one a full pose at that instant gives."""
    scene = scenes.write(tmp_path, scenes.scenario(
        [scenes.person("mia", 2.0, 0.3, body="mesh", path=[{"to": [6.0, 0.3], "speed": 1.2}])],
        duration=3.0, camera={"resolution": [320, 180]}))
    env = gym.make(ID, scenario=str(scene), obs_mode="state", render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(12):
        env.step(np.zeros(2, np.float32))
    world = env.unwrapped.world
    mia = world.people[0]
    before = {i: world.data.mocap_pos[i].copy() for i in mia._mocap.values()}
    image = env.render()
    moved = [i for i, pos in before.items() if not np.array_equal(pos, world.data.mocap_pos[i])]
    mia.update(world.time)  # the full pose at the same instant: nothing moves any more
    again = env.render()
    env.close()
    assert len(moved) >= 4  # the limbs were left behind by the stepping and posed by render()
    assert np.array_equal(image, again)


def test_reward_terms_add_up_and_episode_truncates_at_duration(walk_scene):
    env = gym.make(ID, scenario=walk_scene, obs_mode="state")
    env.reset(seed=0)
    env.action_space.seed(1)
    steps, seen = 0, set()
    while True:
        _, reward, terminated, truncated, info = env.step(env.action_space.sample())
        steps += 1
        terms = info["reward_terms"]
        assert set(terms) == set(TERMS)
        assert sum(terms.values()) == pytest.approx(reward, abs=1e-12) and info["reward"] == reward
        seen |= {k for k, v in terms.items() if v != 0.0}
        if terminated or truncated:
            break
    env.close()
    assert truncated and not terminated
    assert steps == 4 * 15  # frames at k / 15 s up to the 4 s duration, one step each
    assert info["time"] == pytest.approx(4.0, abs=1e-3)
    assert {"distance", "bearing", "progress"} <= seen


@pytest.mark.parametrize("physics", ["kinematic", "mujoco"])
def test_collision_terminates_with_its_penalty(tmp_path, physics):
    path = scenes.write(tmp_path, scenes.scenario([scenes.person("pat", 1.2, 0.0, body="cylinder")]))
    env = gym.make(ID, scenario=str(path), obs_mode="state", physics=physics)
    env.reset(seed=0)
    for _ in range(45):
        _, reward, terminated, truncated, info = env.step(np.array([1.3, 0.0], np.float32))
        if terminated or truncated:
            break
    env.close()
    assert terminated and info["touched_person"]
    assert info["reward_terms"]["collision"] == -10.0 and reward < -9.0


def test_target_out_of_view_longer_than_the_limit_terminates(tmp_path):
    people = [scenes.person("pat", -2.0, 0.0, body="cylinder"), scenes.person("kim", 2.0, 0.0, body="cylinder")]
    path = scenes.write(tmp_path, scenes.scenario(people, target="pat"))
    env = gym.make(ID, scenario=str(path), obs_mode="state", lost_limit=1.0,
                   noise=StateNoise(hide_out_of_view=True))
    obs, info = env.reset(seed=0)
    assert not info["target_in_view"] and obs["has_target"] == 0
    times = []
    while True:
        obs, reward, terminated, truncated, info = env.step(np.zeros(2, np.float32))
        times.append(info["time"])
        assert info["reward_terms"]["lost"] == pytest.approx(-1.0 / 15, rel=0.05)
        if terminated or truncated:
            break
    env.close()
    assert terminated and not truncated and 1.0 < times[-1] <= 1.0 + 1.5 / 15


def test_unknown_scenario_and_obs_mode_list_the_allowed_values():
    with pytest.raises(gym.error.Error, match="nowhere") as err:
        gym.make(ID, scenario="nowhere")
    assert all(name in str(err.value) for name in builtin_names()) and "YAML" in str(err.value)
    with pytest.raises(gym.error.Error, match="image, pipeline, state"):
        gym.make(ID, scenario="close_range", obs_mode="pixels")
    with pytest.raises(gym.error.Error, match="None, rgb_array"):
        PersonFollowingEnv("close_range", render_mode="rgbd")


def test_normalized_actions_map_to_the_robot_limits(walk_scene):
    physical = PersonFollowingEnv(walk_scene, obs_mode="state")
    normalized = PersonFollowingEnv(walk_scene, obs_mode="state", normalized_actions=True)
    np.testing.assert_array_equal(physical.action_space.high, np.float32([0.9, 2.5]))
    np.testing.assert_array_equal(physical.action_space.low, np.float32([-0.9, -2.5]))
    np.testing.assert_array_equal(normalized.action_space.high, [1.0, 1.0])

    def odometry(env, action, steps=12):
        env.reset(seed=2)
        for _ in range(steps):
            obs = env.step(np.asarray(action, np.float32))[0]
        return obs["odometry"]

    full = odometry(physical, [0.9, -2.5])
    assert np.array_equal(full, odometry(normalized, [1.0, -1.0]))
    assert np.array_equal(full, odometry(normalized, [3.0, -3.0]))  # clipped to the box
    assert np.array_equal(odometry(physical, [0.45, 1.25]), odometry(normalized, [0.5, 0.5]))
    assert full[3] > 0.5 and full[4] < -1.0  # it really drove and turned


def test_pipeline_mode_finds_the_target(walk_scene):
    env = gym.make(ID, scenario=walk_scene, obs_mode="pipeline", pipeline=cheap_pipeline())
    env.reset(seed=0)
    for _ in range(12):
        obs, *_ , info = env.step(np.zeros(2, np.float32))
    env.close()
    assert obs["has_target"] == 1 and obs["reid_state"] in (1, 2)  # INITIAL_TRAINING or TRACKING
    true_distance = info["distance"]
    assert np.hypot(*obs["target"][:2]) == pytest.approx(true_distance, abs=0.6)


def test_make_vec_async_runs(walk_scene):
    envs = gym.make_vec(ID, num_envs=2, vectorization_mode="async", scenario=walk_scene, obs_mode="state")
    obs, _ = envs.reset(seed=3)
    for _ in range(5):
        obs, rewards, terminated, truncated, _ = envs.step(envs.action_space.sample())
    envs.close()
    assert obs["target"].shape == (2, 4) and obs["odometry"].shape == (2, 5)
    assert rewards.shape == (2,) and not (terminated.any() or truncated.any())
    assert not np.array_equal(obs["odometry"][0], obs["odometry"][1])


def test_module_prefixed_id_registers_on_make():
    env = gym.make("sim.gym:" + ID, scenario="close_range", duration=1.0)
    assert isinstance(env.unwrapped, PersonFollowingEnv)
    env.close()
