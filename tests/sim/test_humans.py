"""Simulated people: scripted motion, gait, look-alikes, MuJoCo figures and runtime."""
from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest
import trimesh

from mpf.camera import CameraModel, CameraMount, d435i_intrinsics
from mpf.configio import ConfigError, load
from sim.humans import (Appearance, MotionModel, Person, PersonConfig, add_person,
                        derive_lookalike, rgb)
from sim.humans.body import ANKLE_Z, SHOULDER_Z, BodyDims
from sim.humans.figure import parts
from sim.humans.lookalike import MAX_SHIFT
from sim.humans.motion import ACCEL, CORNER_CUT, YAW_RATE

DT = 0.02


def person(**fields) -> PersonConfig:
    return load(PersonConfig, {"name": "p", **fields}, "test")


def run(cfg: PersonConfig, duration: float, robot=(100.0, 100.0)):
    """States of a MotionModel at 50 Hz over ``duration`` s."""
    model = MotionModel(cfg)
    ticks = int(round(duration / DT))
    return [model.advance(k * DT, robot) for k in range(1, ticks + 1)]


def compile_people(cfgs, looks=None):
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[20, 20, 0.1])
    spec.worldbody.add_light(pos=[0, 0, 4], dir=[0, 0, -1],
                             type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
    spec.worldbody.add_camera(name="cam", pos=[0, 0, 0.88], xyaxes=[0, -1, 0, 0, 0, 1],
                              fovy=42.5)
    for i, cfg in enumerate(cfgs):
        add_person(spec, cfg, cfg.appearance if looks is None else looks[i])
    model = spec.compile()
    data = mujoco.MjData(model)
    return model, data, [Person(model, data, cfg, MotionModel(cfg)) for cfg in cfgs]


def move(person: Person, t: float, robot_xy) -> None:
    """Advance a compile_people person's scripted motion to ``t`` (s), then her body."""
    person.motion.advance(t, robot_xy)
    person.update(t)


# --- configuration -------------------------------------------------------------------

def test_yaml_person_validates_and_discriminates_steps():
    cfg = person(body="cylinder", start=dict(x=1.0, y={"uniform": [0.0, 1.0]}),
                 appearance=dict(top=[0.2, 0.3, 0.4], jacket="red"),
                 path=[dict(to=[2, 3], speed=1.0), dict(wait=2), dict(turn=1.5),
                       dict(approach_robot=1.0)],
                 events=[dict(at=3, jacket=False), dict(at=4, speed_scale=0.5)], loop=True)
    assert [type(s).__name__ for s in cfg.path] == ["WalkTo", "Wait", "Turn", "ApproachRobot"]
    assert [type(e).__name__ for e in cfg.events] == ["JacketEvent", "SpeedEvent"]
    assert cfg.path[0].to == (2.0, 3.0)


@pytest.mark.parametrize("fields, message", [
    (dict(path=[dict(go=[1, 2])]), "matches no allowed form"),
    (dict(path=[dict(approach_robot=0.3)]), "out of range"),
    (dict(path=[dict(to=[1, 2], speed=9.0)]), "out of range"),
    (dict(appearance=dict(top="sparkly")), "unknown colour"),
    (dict(appearance=dict(bottom=[0.2, 1.5, 0.0])), "out of range"),
    (dict(loop=True), "loop"),
    (dict(like="p"), "look-alike of itself"),
    (dict(name="a/b"), "without '/'"),
    (dict(name="ana, bo"), "',' \\(bags list"),
    (dict(name=" p"), "surrounding spaces"),
])
def test_bad_person_configs_are_rejected(fields, message):
    with pytest.raises(ConfigError, match=message):
        person(**fields)


# --- scripted motion -------------------------------------------------------------------

@pytest.mark.parametrize("speed, scale", [(1.2, 1.0), (0.8, 1.0), (1.0, 1.4)])
def test_walks_a_straight_leg_at_the_given_speed(speed, scale):
    states = run(person(path=[dict(to=[12.0, 0.0], speed=speed)], speed_scale=scale),
                 12.0 / (speed * scale) + 3.0)
    xs = np.array([s.x for s in states])
    t = DT * np.arange(1, len(xs) + 1)
    t3, t9 = np.interp([3.0, 9.0], xs, t)
    measured = 6.0 / (t9 - t3)
    assert measured == pytest.approx(speed * scale, rel=0.05)
    assert xs[-1] == pytest.approx(12.0, abs=1e-3) and states[-1].speed == 0.0


def test_rounds_every_corner_within_the_cut_turns_smoothly_and_loops():
    square = [[3, 0], [3, 3], [0, 3], [0, 0]]
    states = run(person(path=[dict(to=p, speed=1.2) for p in square], loop=True), 30.0)
    xy = np.array([[s.x, s.y] for s in states])
    nearest = [np.min(np.linalg.norm(xy - p, axis=1)) for p in square]
    assert nearest[-1] < 0.01  # the start: she sets off from it before looping back
    assert all(0.1 < d < 1.05 * CORNER_CUT for d in nearest[:-1])  # rounded, not cut short
    yaw = np.unwrap([s.yaw for s in states])
    assert np.max(np.abs(np.diff(yaw))) <= YAW_RATE * DT + 1e-9
    assert yaw[-1] - yaw[0] > 2 * math.pi  # went round more than once
    # walks on while she turns at the corners, slowed to the rounding speed, not stopped
    speed = np.array([s.speed for s in states[1:]])
    turning = speed[np.abs(np.diff(yaw)) > 0.5 * YAW_RATE * DT]
    assert len(turning) > 4 * 10 and turning.min() > 0.5  # at least 0.2 s per corner
    assert np.percentile(speed, 50) == pytest.approx(1.2)


@pytest.mark.parametrize("turn_deg", [0, 30, 90, 150, 176, 180])
def test_a_corner_never_changes_her_velocity_faster_than_she_accelerates(turn_deg):
    """A corner at a waypoint passed through, straight on to a U-turn: a walker rounds it or
    slows, turns and sets off again, so her world velocity changes by at most ACCEL per
    second (with 10 % for the sub-steps), and she still ends on her last waypoint."""
    turn = math.radians(turn_deg)
    end = [4.0 + 3.0 * math.cos(turn), 3.0 * math.sin(turn)]
    states = run(person(path=[dict(to=[4.0, 0.0], speed=1.2), dict(to=end, speed=1.2)]), 12.0)
    velocity = np.array([[s.vx, s.vy] for s in states])
    jumps = np.linalg.norm(np.diff(velocity, axis=0), axis=1) / DT
    assert jumps.max() <= 1.1 * ACCEL
    assert (states[-1].x, states[-1].y) == pytest.approx(end, abs=1e-3) and states[-1].speed == 0.0


def test_wait_then_turn_in_place():
    states = run(person(start=dict(x=1.0, y=2.0, yaw=0.0),
                        path=[dict(wait=2.0), dict(turn=math.pi / 2), dict(wait=1.0)]), 4.0)
    t = DT * np.arange(1, len(states) + 1)
    yaw = np.array([s.yaw for s in states])
    assert all((s.x, s.y, s.speed) == (1.0, 2.0, 0.0) for s in states)
    assert np.all(yaw[t <= 2.0] == 0.0)
    done = t[np.argmax(np.abs(yaw - math.pi / 2) < 1e-9)]
    assert done == pytest.approx(2.0 + (math.pi / 2) / YAW_RATE, abs=2 * DT)


def test_approach_robot_stops_at_the_distance():
    robot = np.array([6.0, 1.0])
    states = run(person(path=[dict(approach_robot=1.2, speed=1.0)]), 12.0, robot)
    final = states[-1]
    assert np.linalg.norm(robot - [final.x, final.y]) == pytest.approx(1.2, abs=0.01)
    assert final.speed == 0.0
    assert abs(math.remainder(final.yaw - math.atan2(1.0, 6.0), 2 * math.pi)) < 0.01


def test_speed_event_rescales_the_walk():
    states = run(person(path=[dict(to=[20.0, 0.0], speed=1.0)],
                        events=[dict(at=5.0, speed_scale=0.5)]), 10.0)
    speeds = np.array([s.speed for s in states])
    t = DT * np.arange(1, len(states) + 1)
    assert np.allclose(speeds[(t > 3) & (t < 5)], 1.0)
    assert np.allclose(speeds[t > 6], 0.5)


# --- appearance ----------------------------------------------------------------------

LOOK = Appearance(top="red", top_pattern="stripes", pattern_colour="white", bottom="denim",
                  shoes="black", skin="skin_light", hair="long", hair_colour="hair_blond",
                  jacket="green", bag="olive")
DIMS = BodyDims(1.70, 0.45)


def textures(look: Appearance) -> dict[str, np.ndarray]:
    return {p.name: p.texture for p in parts("mesh", DIMS, look)}


@pytest.mark.parametrize("seed", range(5))
def test_lookalike_at_similarity_one_is_identical(seed):
    twin = derive_lookalike(LOOK, 1.0, np.random.default_rng(seed))
    assert twin == LOOK
    a, b = textures(LOOK), textures(twin)
    assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


@pytest.mark.parametrize("seed", range(5))
def test_lookalike_at_half_keeps_the_bottom_and_changes_the_top(seed):
    twin = derive_lookalike(LOOK, 0.5, np.random.default_rng(seed))
    assert (twin.bottom, twin.shoes, twin.skin, twin.hair_colour) == (
        LOOK.bottom, LOOK.shoes, LOOK.skin, LOOK.hair_colour)
    assert np.linalg.norm(rgb(twin.top) - rgb(LOOK.top)) >= 0.3
    a, b = textures(LOOK), textures(twin)
    assert np.array_equal(a["thigh_l"], b["thigh_l"]) and np.array_equal(a["foot_r"], b["foot_r"])
    assert not np.array_equal(a["torso"], b["torso"])


def test_lookalike_drift_grows_as_similarity_falls():
    def mean_top_change(s):
        rng = np.random.default_rng(0)
        return np.mean([np.linalg.norm(rgb(derive_lookalike(LOOK, s, rng).top) - rgb(LOOK.top))
                        for _ in range(200)])
    changes = [mean_top_change(s) for s in (0.95, 0.8, 0.6)]
    assert 0.0 < changes[0] < changes[1] < changes[2]
    lower = derive_lookalike(LOOK, 0.2, np.random.default_rng(1))
    assert lower.bottom != LOOK.bottom


@pytest.mark.parametrize("similarity", (0.55, 0.58, 0.7, 0.9))
def test_a_drifted_colour_is_exactly_its_similaritys_distance_away_even_from_a_saturated_one(similarity):
    rng = np.random.default_rng(3)
    want = MAX_SHIFT * 2.0 * (1.0 - similarity)
    for name in ("red", "white", "black", "yellow"):  # near the RGB cube's faces
        look = dataclasses.replace(LOOK, top=name)
        for _ in range(100):
            top = rgb(derive_lookalike(look, similarity, rng).top)
            assert np.all((top >= 0.0) & (top <= 1.0))
            assert np.linalg.norm(top - rgb(name)) == pytest.approx(want, abs=1e-9), name


def test_every_part_is_a_small_closed_volume():
    total = 0
    for kind in ("mesh", "cylinder"):
        for part in parts(kind, DIMS, LOOK):
            closed = trimesh.Trimesh(part.mesh.vertices, part.mesh.faces)  # merges the UV seam
            assert closed.is_watertight and closed.volume > 1e-5, part.name
            assert part.mesh.visual.uv.shape == (len(part.mesh.vertices), 2)
            assert part.texture.dtype == np.uint8 and part.texture.shape[2] == 3
            total += len(part.mesh.vertices)
    assert total < 1200


# --- compiled figures -----------------------------------------------------------------

def walker(name: str, kind: str, **fields) -> PersonConfig:
    return load(PersonConfig, dict(name=name, body=kind, **fields), "test")


def test_scene_with_people_steps_without_warnings_and_parts_match_geoms():
    cfgs = [walker("a", "mesh", start=dict(x=3, y=1, yaw=-1.5),
                   appearance=dict(jacket="red", bag="olive", hair="long"),
                   path=[dict(to=[3, -2], speed=1.3), dict(approach_robot=1.0)]),
            walker("b", "cylinder", start=dict(x=4, y=0), path=[dict(wait=1), dict(turn=3)]),
            walker("c", "mesh", start=dict(x=5, y=0), appearance=dict(hair="none"))]
    model, data, people = compile_people(cfgs)
    for k in range(100):
        for p in people:
            move(p, k * DT, data.qpos[:2] if model.nq else np.zeros(2))
        mujoco.mj_step(model, data)
    assert np.all(data.warning.number == 0)
    mujoco.mj_forward(model, data)
    for p in people:
        assert np.all(model.geom_group[p.geom_ids()] == 2)
        assert np.all(model.geom_contype[p.geom_ids()] == 0)
        (col,) = p.collision_geom_ids()
        assert (model.geom_group[col], model.geom_contype[col],
                model.geom_conaffinity[col]) == (3, 2, 0)
        for g, verts in zip(p.geom_ids(), p.convex_parts_world()):
            mesh = model.geom_dataid[g]
            local = model.mesh_vert[model.mesh_vertadr[mesh]:][:model.mesh_vertnum[mesh]]
            expect = data.geom_xpos[g] + local @ data.geom_xmat[g].reshape(3, 3).T
            np.testing.assert_allclose(verts, expect, atol=1e-6)
    assert people[0].pose().y < 0.0 and np.linalg.norm(people[0].velocity()) > 1.0


def test_standing_keypoints():
    _, _, (p,) = compile_people([walker("k", "mesh", start=dict(x=2, y=1, yaw=0.5))])
    neck, left, right = p.keypoints_world()
    assert neck[2] == pytest.approx(SHOULDER_Z * 1.70, abs=1e-6)
    assert left[2] == pytest.approx(ANKLE_Z * 1.70, abs=1e-6)
    assert np.linalg.norm(left[:2] - right[:2]) > 0.1
    assert np.allclose((left + right)[:2] / 2, [2, 1], atol=1e-6)


def box_widths(p: Person, ticks, camera: CameraModel) -> tuple[np.ndarray, np.ndarray]:
    """Projected box widths (px) and lateral positions y (m) of ``p`` over ``ticks``."""
    widths, ys = [], []
    for k in ticks:
        move(p, k * DT, np.zeros(2))
        uv, _ = camera.project(np.vstack(p.convex_parts_world()))
        widths.append(uv[:, 0].max() - uv[:, 0].min())
        ys.append(p.pose().y)
    return np.array(widths), np.array(ys)


def test_gait_makes_the_box_width_vary_only_while_walking():
    camera = CameraModel(d435i_intrinsics(640, 360), CameraMount())
    walking = walker("w", "mesh", start=dict(x=3.0, y=2.5, yaw=-math.pi / 2),
                     path=[dict(to=[3.0, -2.5], speed=1.3)])
    standing = walker("s", "mesh", start=dict(x=3.0, y=0.0, yaw=-math.pi / 2))
    _, _, (w, s) = compile_people([walking, standing])
    walk, y = box_widths(w, range(250), camera)
    stand, _ = box_widths(s, range(250), camera)
    middle = walk[np.abs(y) < 0.5]  # about one stride near the image centre, at cruise speed
    assert len(middle) > 30
    assert (middle.max() - middle.min()) / middle.mean() > 0.3
    assert np.ptp(stand) == 0.0


def test_jacket_event_switches_the_material():
    for kind in ("mesh", "cylinder"):
        cfg = walker("j", kind, appearance=dict(jacket="orange", jacket_on=False),
                     events=[dict(at=0.5, jacket=True), dict(at=1.0, jacket=False)])
        model, data, (p,) = compile_people([cfg])
        torso = model.geom("person/j/" + ("torso" if kind == "mesh" else "body")).id
        names = lambda: model.material(model.geom_matid[torso]).name
        seen = []
        for t in (0.0, 0.4, 0.6, 0.9, 1.1):
            move(p, t, np.zeros(2))
            seen.append((p.jacket_on(), names()))
        assert [s[0] for s in seen] == [False, False, True, True, False]
        assert seen[2][1].endswith("/jacket") and not seen[0][1].endswith("/jacket")


def test_rendered_person_shows_its_clothes():
    cfg = walker("r", "mesh", start=dict(x=2.5, y=0.0, yaw=math.pi),
                 appearance=dict(top="red", bottom="blue"))
    model, data, (p,) = compile_people([cfg])
    mujoco.mj_forward(model, data)
    with mujoco.Renderer(model, 180, 320) as renderer:
        renderer.update_scene(data, "cam")
        image = renderer.render().astype(float)
    fy = 90 / math.tan(math.radians(42.5) / 2)  # the test camera's own vertical focal length

    def pixel(y, z):  # a point on the person's front, 2.4 m from the camera
        u, v = 160 - fy * y / 2.4, 90 - fy * (z - 0.88) / 2.4
        return image[int(round(v)), int(round(u))]
    chest, knee = pixel(0.0, 0.72 * 1.70), pixel(BodyDims(1.70, 0.45).hip_y, 0.35 * 1.70)
    assert chest[0] > 1.5 * chest[2] and knee[2] > 1.5 * knee[0]
