"""Arenas: compile and step cleanly, match their layouts, have the documented sizes,
render textured views, and scale their lights."""
from __future__ import annotations

import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import cv2  # noqa: E402

from mpf import configio  # noqa: E402
from mpf.camera import D435I_COLOR_640x360  # noqa: E402
from sim.arenas import (OUTSIDE, ArenaConfig, CorridorParams, LightingConfig, RoomParams,  # noqa: E402
                        build_arena, set_light_scale)

TYPES = ("open", "corridor", "room", "lab_corridor")
CAMERA_HEIGHT = 0.88


def _compile(cfg: ArenaConfig, camera: bool = False, ball: bool = False):
    spec = mujoco.MjSpec()
    layout = build_arena(spec, cfg)
    if camera:  # at the robot's camera height looking along +x (camera -z = world +x)
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, np.array([0, 0, -1, -1, 0, 0, 0, 1, 0], float))
        spec.worldbody.add_camera(name="cam", pos=[0, 0, CAMERA_HEIGHT], quat=quat,
                                  fovy=math.degrees(D435I_COLOR_640x360.vfov))
    if ball:
        body = spec.worldbody.add_body(name="ball", pos=[1.0, 0.0, 0.15])
        body.add_freejoint()
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.1, 0, 0], mass=1.0)
    model = spec.compile()
    return model, mujoco.MjData(model), layout


def _render(model, data) -> np.ndarray:
    mujoco.mj_forward(model, data)
    with mujoco.Renderer(model, 360, 640) as renderer:
        renderer.update_scene(data, "cam")
        return renderer.render()


@pytest.mark.parametrize("arena", TYPES)
def test_compiles_steps_without_warnings_and_floor_supports(arena):
    model, data, _ = _compile(ArenaConfig(type=arena), ball=True)
    for _ in range(100):
        mujoco.mj_step(model, data)
    assert [w.number for w in data.warning] == [0] * len(data.warning)
    assert data.body("ball").xpos[2] == pytest.approx(0.1, abs=5e-3)  # resting on z = 0
    assert model.ngeom < 150 and model.nlight <= 7  # light geometry; fits 8 GL lights + headlight


@pytest.mark.parametrize("arena", TYPES)
def test_naming_groups_and_contacts(arena):
    model, _, layout = _compile(ArenaConfig(type=arena))
    names = [model.geom(i).name for i in range(model.ngeom)]
    names += [model.light(i).name for i in range(model.nlight)]
    names += [model.mesh(i).name for i in range(model.nmesh)]
    names += [model.mat(i).name for i in range(model.nmat)] + [model.tex(i).name for i in range(model.ntex)]
    assert all(n.startswith("arena/") for n in names)
    for i in range(model.ngeom):
        g = model.geom(i)
        if g.name.endswith("/visual"):
            assert (g.group[0], g.contype[0], g.conaffinity[0]) == (2, 0, 0)
        else:
            assert (g.group[0], g.contype[0], g.conaffinity[0]) == (3, 1, 1)
    collision = {model.geom(i).name for i in range(model.ngeom) if model.geom_group[i] == 3}
    assert collision == {ob.name for ob in layout.obstacles} | {"arena/floor"}


def test_corridor_point_queries():
    _, _, layout = _compile(ArenaConfig(type="corridor"))
    assert layout.contains_obstacle((0.0, 1.35)).startswith("arena/corridor_left")
    assert layout.contains_obstacle((4.0, -0.8)) == "arena/pillar_0"
    assert layout.contains_obstacle((4.0, -0.45), margin=0.2) == "arena/pillar_0"  # 0.15 m away
    assert layout.contains_obstacle((4.0, -0.45), margin=0.1) is None
    assert layout.contains_obstacle((1.0, 0.0), margin=0.3) is None
    assert layout.contains_obstacle((6.0, 3.0)) is None  # inside the side passage at x = 6
    assert layout.contains_obstacle((0.0, 3.0)) == OUTSIDE  # behind the left wall
    assert layout.suggested_start() == layout.start and layout.start.x == 0.0


def test_corridor_segment_queries():
    _, _, layout = _compile(ArenaConfig(type="corridor"))
    assert layout.segment_blocked((0, 0), (0, 3)).startswith("arena/corridor_left")
    assert layout.segment_blocked((-1.5, 0), (17.5, 0), margin=0.3) is None
    assert layout.segment_blocked((6.0, 0), (6.0, 4.0), margin=0.2) is None  # through the doorway
    assert layout.segment_blocked((6.0, 0), (6.0, 5.0)).startswith("arena/corridor_left_passage0")
    assert layout.segment_blocked((3.0, -1.0), (5.0, -0.6)) == "arena/pillar_0"
    assert layout.segment_blocked((3.0, 0.0), (5.0, 0.0), margin=0.65) == "arena/pillar_0"  # 0.6 m away
    assert layout.segment_blocked((3.0, 0.0), (5.0, 0.0), margin=0.55) is None


def test_oriented_rectangle_queries_and_polygons():
    _, _, layout = _compile(ArenaConfig(type="room"))
    leaf = next(ob for ob in layout.obstacles if ob.name == "arena/door_leaf")
    assert abs(math.sin(leaf.yaw)) > 0.9  # swung open, roughly across y
    along = np.array([math.cos(leaf.yaw), math.sin(leaf.yaw)])
    across = np.array([-along[1], along[0]])
    centre = np.array([leaf.cx, leaf.cy])
    assert layout.contains_obstacle(centre + 0.9 * leaf.hx * along) == "arena/door_leaf"
    assert layout.contains_obstacle(centre + 0.9 * leaf.hx * along + 0.1 * across) is None
    assert layout.segment_blocked(centre - 0.3 * across, centre + 0.3 * across) == "arena/door_leaf"
    assert layout.contains_obstacle((0.0, 0.0), margin=0.3) is None
    polys = layout.polygons()
    assert len(polys) == len(layout.obstacles)
    leaf_poly = polys[layout.obstacles.index(leaf)]
    assert leaf_poly.shape == (4, 2) and np.allclose(leaf_poly.mean(axis=0), centre)
    assert np.allclose(np.linalg.norm(leaf_poly[1] - leaf_poly[0]), 2 * leaf.hx)


def _ray(model, data, origin, direction) -> float:
    geomid = np.zeros(1, np.int32)
    groups = np.array([0, 0, 0, 1, 0, 0], np.uint8)  # collision geoms only
    return mujoco.mj_ray(model, data, np.asarray(origin, float), np.asarray(direction, float),
                         groups, 1, -1, geomid)


def test_corridor_is_2_5_m_wide_with_real_doorways():
    model, data, _ = _compile(ArenaConfig(type="corridor"))
    mujoco.mj_forward(model, data)
    for x in (-1.0, 2.0, 9.5, 17.0):
        assert _ray(model, data, (x, 0, 1.0), (0, 1, 0)) == pytest.approx(1.25, abs=1e-9)
        assert _ray(model, data, (x, 0, 1.0), (0, -1, 0)) == pytest.approx(1.25, abs=1e-9)
    assert _ray(model, data, (6.0, 0, 1.0), (0, 1, 0)) == pytest.approx(4.25, abs=1e-9)
    assert _ray(model, data, (0, 0, 1.0), (1, 0, 0)) == pytest.approx(18.0, abs=1e-9)  # far end wall
    assert _ray(model, data, (0, -0.8, 1.0), (1, 0, 0)) == pytest.approx(4.0 - 0.2, abs=1e-9)  # pillar


def test_room_is_8_by_6_m():
    cfg = ArenaConfig(type="room", room=RoomParams(furniture=False))
    model, data, layout = _compile(cfg)
    mujoco.mj_forward(model, data)
    x_len = _ray(model, data, (0, 0, 1.0), (1, 0, 0)) + _ray(model, data, (0, 0, 1.0), (-1, 0, 0))
    y_len = _ray(model, data, (0, 0, 1.0), (0, 1, 0)) + _ray(model, data, (0, 0, 1.0), (0, -1, 0))
    assert (x_len, y_len) == (pytest.approx(8.0), pytest.approx(6.0))
    assert layout.regions[0] == type(layout.regions[0])(-1.5, -3.0, 6.5, 3.0)
    furnished = _compile(ArenaConfig(type="room"))[2]
    assert len(furnished.obstacles) > len(layout.obstacles) + 5


@pytest.mark.parametrize("arena", TYPES)
def test_camera_view_is_textured_and_coloured(arena):
    model, data, _ = _compile(ArenaConfig(type=arena), camera=True)
    image = _render(model, data)
    cv2.imwrite(f"/tmp/arena_{arena}.png", cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
    assert image.shape == (360, 640, 3)
    assert image.std() > 20.0
    rows = image.reshape(36, 10, 640, 3).std(axis=(1, 2)).mean()  # structure in every band
    assert rows > 8.0
    chroma = image.max(axis=2).astype(int) - image.min(axis=2)
    assert chroma.mean() > 8.0  # not plain grey
    assert 50 < image.mean() < 210  # neither dark nor blown out


def test_light_scale_dims_and_restores():
    model, data, layout = _compile(ArenaConfig(type="corridor"), camera=True)
    bright = _render(model, data)
    set_light_scale(model, layout, 0.3)
    dim = _render(model, data)
    assert dim.mean() < 0.5 * bright.mean()
    assert np.allclose(model.vis.headlight.ambient, 0.3 * np.array(layout.ambient))
    set_light_scale(model, layout, 1.0)
    assert np.array_equal(_render(model, data), bright)


def test_shadows_option_and_intensity():
    model = _compile(ArenaConfig(type="corridor"))[0]
    assert not model.light_castshadow.any()
    lit = LightingConfig(shadows=True, intensity=2.0)
    shadowed = _compile(ArenaConfig(type="corridor", lighting=lit))[0]
    spots = [i for i in range(shadowed.nlight) if shadowed.light(i).name != "arena/light_bounce"]
    assert shadowed.light_castshadow[spots].all()
    assert np.allclose(shadowed.light_diffuse[spots], 2.0 * model.light_diffuse[spots])


def test_config_validation_and_resolution():
    with pytest.raises(configio.ConfigError, match=r"type: 'cave'.*'open', 'corridor', 'room', 'lab_corridor'"):
        configio.load(ArenaConfig, {"type": "cave"}, "scene.yaml", "arena")
    cfg = configio.load(ArenaConfig, {"type": "corridor", "corridor": {
        "length": 30, "openings": [{"x": 5, "side": "right", "width": 2.0}], "pillars": [[3, 0.5]]},
        "lighting": {"intensity": {"uniform": [0.5, 1.5]}}}, "scene.yaml", "arena")
    assert cfg.corridor.openings[0].side == "right" and cfg.corridor.pillars == ((3.0, 0.5),)
    with pytest.raises(TypeError, match="resolve"):
        build_arena(mujoco.MjSpec(), cfg)
    resolved = configio.resolve(cfg, np.random.default_rng(1))
    assert 0.5 <= resolved.lighting.intensity <= 1.5
    layout = build_arena(mujoco.MjSpec(), resolved)
    assert layout.contains_obstacle((3.0, 0.5)) == "arena/pillar_0"
    assert layout.contains_obstacle((5.0, -2.0)) is None  # the configured right doorway
    with pytest.raises(configio.ConfigError, match="pillar"):
        configio.load(ArenaConfig, {"corridor": {"pillars": [[3, 1.2]]}}, "scene.yaml", "arena")
    with pytest.raises(configio.ConfigError, match="overlap"):
        configio.load(ArenaConfig, {"corridor": {"openings": [{"x": 5, "side": "left"},
                                                              {"x": 6, "side": "left"}]}}, "s.yaml")


@pytest.mark.parametrize("corridor, says", [
    ({"length": 10}, "opening [14.25, 16.75] m is not inside the corridor x range [-2, 8] m (0.3 m from the ends); "
                     "it is one of the default openings"),
    ({"length": 10, "openings": []}, "pillar at (8.5, 0.8) m is not inside the corridor; it is one of the default pillars"),
])
def test_a_default_doorway_or_pillar_outside_a_short_corridor_says_it_is_a_default(corridor, says):
    with pytest.raises(configio.ConfigError) as caught:
        configio.load(ArenaConfig, {"type": "corridor", "corridor": corridor}, "scene.yaml", "arena")
    assert says in str(caught.value) and "set " in str(caught.value)
    with pytest.raises(configio.ConfigError) as own:  # a listed one is the user's own: no hint
        configio.load(ArenaConfig, {"corridor": {"length": 10, "openings": [], "pillars": [[9.0, 0.0]]}}, "s.yaml")
    assert "default" not in str(own.value)


def test_start_must_be_clear():
    cfg = ArenaConfig(type="corridor", corridor=CorridorParams(pillars=((0.3, 0.0),)))
    with pytest.raises(ValueError, match="arena/pillar_0"):
        build_arena(mujoco.MjSpec(), cfg)


def test_texture_seed_is_deterministic():
    a = _compile(ArenaConfig(type="room"))[0]
    b = _compile(ArenaConfig(type="room"))[0]
    c = _compile(ArenaConfig(type="room", texture_seed=7))[0]
    assert np.array_equal(a.tex_data, b.tex_data)
    assert not np.array_equal(a.tex_data, c.tex_data)
