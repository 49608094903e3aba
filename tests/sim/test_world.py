"""Whole-world checks: every built-in scene, the camera against the pinhole model,
people as the camera sees them."""
import math
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from mpf.configio import ConfigError
from mpf.types import Command
from sim.camera import Renderer
from sim.groundtruth import label_image, visible_boxes
from sim.scenario import builtin_names, load_scenario, resolve_scenario
from sim.world import World
from tests.sim import scenes


def build(tmp_path, data, seed=0) -> World:
    scenario, source = load_scenario(str(scenes.write(tmp_path, data)))
    return World(resolve_scenario(scenario, seed), source, seed)


def boxes_now(world: World, renderer: Renderer):
    world.update_people()
    mujoco.mj_forward(world.model, world.data)
    labels = label_image(renderer.render_geom_ids(world.data), world.geom_to_person)
    return visible_boxes(labels, len(world.people))[0]


STRESS_SCENES = sorted(str(p) for p in (Path(__file__).parents[2] / "experiments" / "stress_scenes").glob("*.yaml"))


@pytest.mark.parametrize("name", builtin_names() + STRESS_SCENES)
def test_builtin_scene_steps_two_seconds_of_random_commands_without_warnings(name):
    scenario, source = load_scenario(name)
    world = World(resolve_scenario(scenario, 0), source, 0)
    rng = np.random.default_rng(0)
    for tick in range(100):  # 2 s at 50 Hz
        if tick % 5 == 0:
            world.robot.command(Command(rng.uniform(-1.5, 1.5), rng.uniform(-5, 5)), world.time)
        world.update_people()
        world.robot.control_step(world.time)
        world.step(10)
    assert world.warnings() == {}
    assert np.isfinite(world.data.qpos).all()


@pytest.mark.parametrize("people, field, says", [
    ([scenes.person("p", 3.0, 0.0, events=[{"at": 1.0, "jacket": True}])],
     "people[0].events", "appearance.jacket is null"),
    ([scenes.person("p", 3.0, 0.0), scenes.person("q", 4.0, 1.0, like="p", similarity=0.9,
                                                  events=[{"at": 1.0, "jacket": False}])],
     "people[1].events", "the clothes she takes from 'p' have none"),
])
def test_jacket_events_without_a_jacket_are_a_config_error_naming_the_field(tmp_path, people, field, says):
    with pytest.raises(ConfigError) as caught:
        build(tmp_path, scenes.scenario(people))
    assert str(caught.value).startswith(f"{tmp_path / 'scene.yaml'}: {field}: ")
    assert says in str(caught.value)


@pytest.mark.parametrize("cut_in, field", [
    ({"at": 1.0, "start": [1.0, 6.0]}, "faults.cut_in.start"),
    ({"at": 1.0, "start": [1.0, -2.0], "via": [[2.0, -3.0], [1.0, 9.0]]}, "faults.cut_in.via[1]"),
])
def test_a_cut_in_off_the_floor_is_named_by_its_fault_field_not_by_a_person_the_file_lacks(tmp_path, cut_in, field):
    data = scenes.scenario([scenes.person("p", 3.0, 0.0)], arena={"type": "open", "open": {"size": 10.0}},
                           faults={"cut_in": cut_in})
    with pytest.raises(ConfigError, match=rf"^{tmp_path / 'scene.yaml'}: {re.escape(field)}: .* off the arena's floor"):
        build(tmp_path, data)


def test_camera_renders_points_where_the_pinhole_model_puts_them(tmp_path):
    """Small spheres at known positions, across the whole image, land within 1 px of
    the projection by mpf's CameraModel (intrinsics + mount from the robot config)."""
    world = build(tmp_path, scenes.scenario([scenes.person("p", 12.0, 5.0)]))
    cam = world.camera
    k = cam.intrinsics
    # pixel targets across the image, including the corners, at 2 m depth (above the floor)
    targets = [(k.cx, k.cy), (2.0, 2.0), (k.width - 2.0, 3.0), (4.0, k.height - 4.0),
               (k.width - 3.0, k.height - 3.0), (100.0, 250.0)]
    depth = 2.0
    opt = np.array([[(u - k.cx) * depth / k.fx, (v - k.cy) * depth / k.fy, depth] for u, v in targets])
    points_base = cam.optical_to_base(opt)
    spec = mujoco.MjSpec()
    scenario = world.scenario
    from sim.arenas import build_arena
    from sim.camera import add_camera
    from sim.robot import BASE_LINK_BODY, CAMERA_LINK_BODY, add_dingo
    build_arena(spec, scenario.arena)
    add_dingo(spec, scenario.robot)
    add_camera(spec, CAMERA_LINK_BODY, scenario.camera)
    base = world.data.body(BASE_LINK_BODY)  # the robot as built, resting on the floor
    points_world = points_base @ base.xmat.reshape(3, 3).T + base.xpos
    for i, p in enumerate(points_world):
        spec.worldbody.add_geom(name=f"marker{i}", type=mujoco.mjtGeom.mjGEOM_SPHERE,
                                size=[0.006, 0, 0], pos=p, contype=0, conaffinity=0, group=2)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    renderer = Renderer(model, scenario.camera)
    ids = renderer.render_geom_ids(data)
    for i, (u, v) in enumerate(targets):
        ys, xs = np.nonzero(ids == model.geom(f"marker{i}").id)
        assert len(xs) > 0, f"marker {i} not rendered"
        # pixel centres are at +0.5 in the pinhole convention used by mpf
        error = np.hypot(xs.mean() + 0.5 - u, ys.mean() + 0.5 - v)
        assert error < 1.0, (i, xs.mean(), ys.mean(), u, v)


def test_colour_camera_horizontal_fov_is_69_4_degrees(tmp_path):
    world = build(tmp_path, scenes.scenario([scenes.person("p", 5.0, 0.0)]))
    k = world.camera.intrinsics
    assert math.degrees(k.hfov) == pytest.approx(69.4, abs=0.5)
    assert world.model.cam_resolution[0].tolist() == [640, 360]


@pytest.mark.parametrize("distance", [2.0, 4.0, 6.0])
def test_cylinder_person_box_width_is_fx_width_over_distance(tmp_path, distance):
    world = build(tmp_path, scenes.scenario(
        [scenes.person("c", distance, 0.0, body="cylinder", shoulder_width=0.5)]))
    renderer = Renderer(world.model, world.scenario.camera)
    box = boxes_now(world, renderer)[0]
    expected = world.camera.intrinsics.fx * 0.5 / distance
    assert box[2] - box[0] == pytest.approx(expected, rel=0.05)


@pytest.mark.parametrize("arena", ["open", "corridor"])
def test_a_person_at_arms_length_is_rendered_not_clipped(tmp_path, arena):
    world = build(tmp_path, scenes.scenario([scenes.person("c", 0.45, 0.0, yaw=math.pi)],
                                            arena={"type": arena}))
    renderer = Renderer(world.model, world.scenario.camera)
    world.update_people()
    mujoco.mj_forward(world.model, world.data)
    labels = label_image(renderer.render_geom_ids(world.data), world.geom_to_person)
    assert (labels == 0).mean() > 0.5  # the torso fills most of the view


def _widths_times_range(world: World, renderer: Renderer, seconds: float) -> np.ndarray:
    out = []
    k = world.camera.intrinsics
    for _ in range(int(seconds * 50)):
        world.step(10)
        box = boxes_now(world, renderer)[0]
        pose = world.people[0].pose()
        if box is not None and box[0] > 2 and box[2] < k.width - 2:
            out.append((box[2] - box[0]) * math.hypot(pose.x, pose.y - 0.0))
    return np.array(out)


def test_walking_mesh_person_box_width_varies_with_the_gait(tmp_path):
    walker = scenes.person("w", 3.5, -2.5, yaw=math.pi / 2, body="mesh",
                           path=[{"to": [3.5, 2.5], "speed": 1.3}])
    stander = scenes.person("s", 3.5, 0.0, yaw=math.pi / 2, body="mesh")
    widths = {}
    for name, who in (("walking", walker), ("standing", stander)):
        world = build(tmp_path, scenes.scenario([who]))
        renderer = Renderer(world.model, world.scenario.camera)
        w = _widths_times_range(world, renderer, 3.0)
        assert len(w) > 20
        widths[name] = (w.max() - w.min()) / w.mean()
    assert widths["walking"] > 0.25
    assert widths["standing"] < 0.02


def test_person_follows_waypoints_at_the_given_speed(tmp_path):
    walker = scenes.person("w", 0.0, 3.0, body="mesh",
                           path=[{"to": [8.0, 3.0], "speed": 1.1}, {"to": [8.0, -3.0], "speed": 0.7}])
    world = build(tmp_path, scenes.scenario([walker], duration=20.0))
    track = []
    for _ in range(50 * 19):
        world.step(10)
        world.update_people()
        p = world.people[0].pose()
        track.append((world.time, p.x, p.y))
    track = np.array(track)
    leg1 = track[(track[:, 1] > 2.0) & (track[:, 1] < 6.0) & (track[:, 2] > 2.9)]
    speed1 = (leg1[-1, 1] - leg1[0, 1]) / (leg1[-1, 0] - leg1[0, 0])
    leg2 = track[(track[:, 2] < 2.0) & (track[:, 2] > -2.0) & (track[:, 1] > 7.9)]
    speed2 = -(leg2[-1, 2] - leg2[0, 2]) / (leg2[-1, 0] - leg2[0, 0])
    assert speed1 == pytest.approx(1.1, rel=0.05)
    assert speed2 == pytest.approx(0.7, rel=0.05)
    assert np.linalg.norm(track[-1, 1:] - [8.0, -3.0]) < 0.05


def _mean_colours(tmp_path, similarity: float) -> tuple[np.ndarray, np.ndarray]:
    original = scenes.person("a", 3.0, 0.6, yaw=math.pi, body="mesh",
                             appearance={"top": "red", "top_pattern": "stripes", "bottom": "denim"})
    copy = scenes.person("b", 3.0, -0.6, yaw=math.pi, body="mesh", like="a", similarity=similarity)
    world = build(tmp_path, scenes.scenario([original, copy]))
    renderer = Renderer(world.model, world.scenario.camera)
    world.update_people()
    mujoco.mj_forward(world.model, world.data)
    rgb = renderer.render_rgb(world.data).astype(float)
    labels = label_image(renderer.render_geom_ids(world.data), world.geom_to_person)
    return rgb[labels == 0].mean(0), rgb[labels == 1].mean(0)


def test_lookalike_at_similarity_one_renders_with_the_originals_colours(tmp_path):
    a, b = _mean_colours(tmp_path, 1.0)
    assert np.abs(a - b).max() < 6.0
    a0, b0 = _mean_colours(tmp_path, 0.0)
    assert np.abs(a0 - b0).max() > 15.0


def test_1280x720_renders_at_full_resolution(tmp_path):
    world = build(tmp_path, scenes.scenario([scenes.person("p", 3.0, 0.0)],
                                            camera={"resolution": [1280, 720]}))
    renderer = Renderer(world.model, world.scenario.camera)
    rgb = renderer.render_rgb(world.data)
    assert rgb.shape == (720, 1280, 3)
    assert world.camera.intrinsics.fx == pytest.approx(918.6)
