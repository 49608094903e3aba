"""The built-in scenario suite (sim/scenes/) and the arena's timed lighting changes."""
import dataclasses

import mujoco
import numpy as np
import pytest

from mpf.configio import ConfigError, Uniform, load
from sim.arenas import ArenaConfig, LightChange, build_arena, light_scale_at
from sim.camera import Renderer
from sim.scenario import builtin_names, check_geometry, load_scenario, resolve_scenario
from sim.world import World
from tests.sim import scenes

PAPER_ANALOGUES = ("corridor1", "corridor2", "lab_corridor", "room")
ICVS_CASES = ("corridor_corners", "multi_crossings", "same_clothes")
OTHER_CASES = ("clothes_change", "illumination_change", "crowd", "close_range", "distance_sweep",
               "long_term")


def uniform_paths(obj, path="") -> list[str]:
    """Field paths of every Uniform inside a config object."""
    if isinstance(obj, Uniform):
        return [path]
    if isinstance(obj, tuple):
        return [p for i, v in enumerate(obj) for p in uniform_paths(v, f"{path}[{i}]")]
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return [p for f in dataclasses.fields(obj) for p in uniform_paths(getattr(obj, f.name), f"{path}.{f.name}")]
    return []


def value_at(obj, path: str):
    for part in path.replace("[", ".[").strip(".").split("."):
        obj = obj[int(part[1:-1])] if part.startswith("[") else getattr(obj, part)
    return obj


def test_suite_has_the_named_cases_each_described():
    names = builtin_names()
    assert len(names) >= 12
    assert set(PAPER_ANALOGUES + ICVS_CASES + OTHER_CASES) <= set(names)
    for name in names:
        assert len(load_scenario(name)[0].description.split()) >= 15, f"{name} needs a description"


@pytest.mark.parametrize("name", builtin_names())
def test_builtin_resolves_deterministically_and_passes_geometry_checks(name):
    scenario, source = load_scenario(name)
    first, again, other = (resolve_scenario(scenario, s) for s in (0, 0, 1))
    assert first == again
    randoms = uniform_paths(scenario)
    if randoms:
        assert any(value_at(first, p) != value_at(other, p) for p in randoms)
        assert all(isinstance(value_at(first, p), float) for p in randoms)
    for resolved in (first, other):
        layout = build_arena(mujoco.MjSpec(), resolved.arena)
        check_geometry(resolved, layout, source)


@pytest.mark.parametrize("name", [n for n in builtin_names() if n not in ("close_range", "distance_sweep")])
def test_new_builtins_declare_random_elements(name):
    assert uniform_paths(load_scenario(name)[0]), f"{name} declares nothing random"


def test_light_schedule_is_piecewise_linear_and_exact():
    changes = (LightChange(at=10.0, scale=0.3, ramp=2.0), LightChange(at=20.0, scale=1.0, ramp=4.0))
    expected = {0.0: 1.0, 9.999: 1.0, 10.0: 1.0, 11.0: 0.65, 12.0: 0.3, 19.0: 0.3, 21.0: 0.475,
                24.0: 1.0, 99.0: 1.0}
    for t, level in expected.items():
        assert light_scale_at(changes, t) == pytest.approx(level, abs=1e-12), t
    assert light_scale_at(changes[::-1], 21.0) == light_scale_at(changes, 21.0)  # time order
    step_then_cut = (LightChange(at=1.0, scale=2.0), LightChange(at=2.0, scale=0.0, ramp=2.0),
                     LightChange(at=3.0, scale=1.0, ramp=1.0))
    assert light_scale_at(step_then_cut, 1.0) == 2.0  # ramp 0 = a step
    assert light_scale_at(step_then_cut, 3.0) == pytest.approx(1.0)  # cut mid-ramp: starts from 1.0
    assert light_scale_at(step_then_cut, 3.5) == pytest.approx(1.0)
    assert light_scale_at((), 5.0) == 1.0


def test_lighting_changes_are_validated_by_field():
    ok = load(ArenaConfig, {"lighting": {"changes": [{"at": {"uniform": [1, 2]}, "scale": 0.3}]}}, "s.yaml")
    assert ok.lighting.changes[0].ramp == 0.0 and ok.lighting.changes[0].at == Uniform((1.0, 2.0))
    bad = [({"at": 1.0, "scale": 5.0}, r"s\.yaml: arena\.lighting\.changes\[0\]\.scale: 5\.0 is out of range"),
           ({"at": -1.0, "scale": 0.5}, r"changes\[0\]\.at: -1\.0 is out of range"),
           ({"at": 1.0, "scale": 0.5, "ramp": -2}, r"changes\[0\]\.ramp: -2\.0 is out of range"),
           ({"scale": 0.5}, r"changes\[0\]\.at: missing required field"),
           ({"at": 1.0, "scale": 0.5, "fade": 1}, r"changes\[0\]\.fade: unknown field")]
    for change, message in bad:
        with pytest.raises(ConfigError, match=message) as info:
            load(ArenaConfig, {"lighting": {"changes": [change]}}, "s.yaml", "arena")
        assert "\n" not in str(info.value)


def test_world_dims_the_lights_on_schedule(tmp_path):
    lighting = {"changes": [{"at": {"uniform": [0.2, 0.3]}, "scale": 0.3, "ramp": 0.2}]}
    data = scenes.scenario([scenes.person("p", 3.0, 0.0)], arena={"type": "corridor", "lighting": lighting})
    scenario, source = load_scenario(str(scenes.write(tmp_path, data)))
    world = World(resolve_scenario(scenario, 0), source, 0)
    at = world.scenario.arena.lighting.changes[0].at
    assert 0.2 <= at <= 0.3
    renderer = Renderer(world.model, world.scenario.camera)
    built = world.model.light_diffuse.copy()
    ambient = world.model.vis.headlight.ambient.copy()
    try:
        mujoco.mj_forward(world.model, world.data)
        bright = renderer.render_rgb(world.data).astype(float).mean()
        seen = {}
        for t in (round(at - 0.05, 3), round(at + 0.1, 3), 0.6):
            world.step(int(round((t - world.time) / world.model.opt.timestep)))
            world.update_people()
            seen[t] = world.light_scale
            assert world.light_scale == pytest.approx(light_scale_at(world.scenario.arena.lighting.changes,
                                                                     world.time), abs=1e-12)
            assert np.allclose(world.model.light_diffuse, built * world.light_scale, atol=1e-12)
            assert np.allclose(world.model.vis.headlight.ambient, ambient * world.light_scale, atol=1e-7)
        mujoco.mj_forward(world.model, world.data)
        dim = renderer.render_rgb(world.data).astype(float).mean()
    finally:
        renderer.close()
    values = list(seen.values())
    assert values[0] == 1.0 and values[1] == pytest.approx(0.65, abs=0.01) and values[2] == pytest.approx(0.3)
    assert dim < 0.55 * bright
