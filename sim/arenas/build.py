"""Build an arena plan into a mujoco.MjSpec, and scale its lights at run time.

Every solid gets a collision primitive (group 3, contype = conaffinity = 1) named after
its obstacle and a textured visual mesh (group 2, no contacts) named "<name>/visual".
"""
from __future__ import annotations

import functools
import math

import mujoco
import numpy as np

from mpf.configio import Uniform
from mpf.types import Pose2D
from sim.arenas.config import ArenaConfig, LightingConfig
from sim.arenas.floorplans import PLANNERS
from sim.arenas.layout import ArenaLayout, Circle, LightInfo, Rect
from sim.arenas.meshes import box_mesh, cylinder_mesh
from sim.arenas.plan import WALL_THICKNESS, LightPlacement, Plan, Solid
from sim.arenas.textures import MATERIALS

COLLISION_GROUP = 3
VISUAL_GROUP = 2
START_CLEARANCE = 0.4
"""Obstacles must keep this distance (m) from the robot start at the origin."""
LIGHT_TINT = (1.0, 0.96, 0.88)
"""Warm-white colour of every arena light (multiplies the diffuse level)."""
SPECULAR_FRACTION = 0.3
"""Light specular level as a fraction of its diffuse level."""
SPOT_CUTOFF = 80.0
"""Ceiling spotlight cone half-angle (deg); the classic renderer wants degrees."""
SPOT_ATTENUATION = (1.0, 0.0, 0.03)
"""Ceiling light (constant, linear, quadratic) attenuation."""


def build_arena(spec: mujoco.MjSpec, cfg: ArenaConfig) -> ArenaLayout:
    """Add the arena `cfg.type` (geoms, materials, lights, sky) to `spec`; return its layout.

    `cfg` must be resolved (no Uniform left; see mpf.configio.resolve). Also sets the
    model's headlight to a pure ambient light of level `cfg.lighting.ambient`.
    """
    if isinstance(cfg.lighting.intensity, Uniform):
        raise TypeError("lighting.intensity is still a Uniform; resolve the config first "
                        "(mpf.configio.resolve)")
    plan = PLANNERS[cfg.type](getattr(cfg, cfg.type))
    level = float(cfg.lighting.intensity)
    lights = tuple(_light_info(lp, cfg.lighting, level) for lp in plan.lights)
    layout = ArenaLayout(plan.arena_type, tuple(s.shape for s in plan.solids), plan.regions,
                         Pose2D(0.0, 0.0, 0.0), lights, (cfg.lighting.ambient * level,) * 3)
    blocked = layout.contains_obstacle((0.0, 0.0), START_CLEARANCE)
    if blocked:
        raise ValueError(f"{blocked} is within {START_CLEARANCE} m of the robot start (origin)")

    on_planes = {plan.floor_material} | ({"ceiling"} if plan.ceiling is not None else set())
    for name in sorted(on_planes | {s.material for s in plan.solids}):
        _add_material(spec, name, cfg.texture_seed, on_plane=name in on_planes)
    spec.add_texture(name="arena/sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, rgb1=[0.55, 0.7, 0.9],
                     rgb2=[0.95, 0.96, 1.0], width=128, height=768)
    _add_planes(spec, plan, layout.bounds)
    meshes: dict[tuple, str] = {}
    for solid in plan.solids:
        _add_solid(spec, solid, meshes)
    for lp, info in zip(plan.lights, lights):
        _add_light(spec, lp, info, cfg.lighting.shadows and lp.shadows)
    head = spec.visual.headlight
    head.ambient, head.diffuse, head.specular, head.active = layout.ambient, [0, 0, 0], [0, 0, 0], 1
    return layout


def set_light_scale(model: mujoco.MjModel, layout: ArenaLayout, scale: float) -> None:
    """Scale the arena's lights (diffuse, specular) and ambient to `scale` x their as-built
    values, in place; takes effect at the next rendered frame."""
    for info in layout.lights:
        i = model.light(info.name).id
        model.light_diffuse[i] = np.asarray(info.diffuse) * scale
        model.light_specular[i] = np.asarray(info.specular) * scale
    model.vis.headlight.ambient[:] = np.asarray(layout.ambient) * scale


def _light_info(lp: LightPlacement, lighting: LightingConfig, level: float) -> LightInfo:
    diffuse = tuple(lighting.diffuse * lp.level * level * c for c in LIGHT_TINT)
    return LightInfo(lp.name, diffuse, tuple(SPECULAR_FRACTION * d for d in diffuse))


@functools.lru_cache(maxsize=32)
def _texture_image(name: str, seed: int) -> np.ndarray:
    """(H, W, 3) uint8 image of material `name`; one fixed stream per (seed, material)."""
    image = MATERIALS[name].make(np.random.default_rng([seed, list(MATERIALS).index(name)]))
    image.flags.writeable = False
    return image


def _add_material(spec: mujoco.MjSpec, name: str, seed: int, on_plane: bool) -> None:
    """Texture + material "arena/<name>". Planes need texuniform (texrepeat per metre);
    meshes must not have it (their texcoords, in metres, are multiplied by texrepeat)."""
    image = _texture_image(name, seed)
    full = f"arena/{name}"
    tex = spec.add_texture(name=full, type=mujoco.mjtTexture.mjTEXTURE_2D,
                           width=image.shape[1], height=image.shape[0], nchannel=3)
    tex.data = image.tobytes()
    m = MATERIALS[name]
    mat = spec.add_material(name=full, texrepeat=[1.0 / m.size[0], 1.0 / m.size[1]],
                            texuniform=on_plane, specular=m.specular, shininess=m.shininess)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = full


def _add_planes(spec: mujoco.MjSpec, plan: Plan, bounds: tuple[float, float, float, float]) -> None:
    """Floor (collision + visual) at z = 0 and the ceiling (visual, facing down)."""
    x0, y0, x1, y1 = bounds
    pad = 2 * WALL_THICKNESS
    centre = [(x0 + x1) / 2, (y0 + y1) / 2, 0.0]
    size = [(x1 - x0) / 2 + pad, (y1 - y0) / 2 + pad, 1.0]
    plane = mujoco.mjtGeom.mjGEOM_PLANE
    body = spec.worldbody
    body.add_geom(name="arena/floor", type=plane, size=size, pos=centre, group=COLLISION_GROUP,
                  contype=1, conaffinity=1, rgba=[0.5, 0.5, 0.5, 0.3])
    body.add_geom(name="arena/floor/visual", type=plane, size=size, pos=centre,
                  group=VISUAL_GROUP, contype=0, conaffinity=0, material=f"arena/{plan.floor_material}")
    if plan.ceiling is not None:
        body.add_geom(name="arena/ceiling/visual", type=plane, size=size,
                      pos=[centre[0], centre[1], plan.ceiling], quat=[0.0, 1.0, 0.0, 0.0],
                      group=VISUAL_GROUP, contype=0, conaffinity=0, material="arena/ceiling")


def _add_solid(spec: mujoco.MjSpec, solid: Solid, meshes: dict[tuple, str]) -> None:
    shape = solid.shape
    hz = shape.height / 2
    pos = [shape.cx, shape.cy, hz]
    if isinstance(shape, Rect):
        kind, size = mujoco.mjtGeom.mjGEOM_BOX, [shape.hx, shape.hy, hz]
        quat = [math.cos(shape.yaw / 2), 0.0, 0.0, math.sin(shape.yaw / 2)]
        key = ("box", *np.round(size, 4))
    elif isinstance(shape, Circle):
        kind, size, quat = mujoco.mjtGeom.mjGEOM_CYLINDER, [shape.radius, hz, 0.0], [1.0, 0.0, 0.0, 0.0]
        key = ("cylinder", round(shape.radius, 4), round(hz, 4))
    else:
        raise TypeError(f"unknown obstacle shape {shape!r}")
    if key not in meshes:
        verts, faces, uvs = box_mesh(*size) if isinstance(shape, Rect) else cylinder_mesh(shape.radius, hz)
        meshes[key] = f"arena/mesh_{len(meshes)}"
        spec.add_mesh(name=meshes[key], uservert=verts.ravel(), userface=faces.ravel(),
                      usertexcoord=uvs.ravel())
    body = spec.worldbody
    body.add_geom(name=shape.name, type=kind, size=size, pos=pos, quat=quat,
                  group=COLLISION_GROUP, contype=1, conaffinity=1, rgba=[0.8, 0.3, 0.3, 0.5])
    body.add_geom(name=f"{shape.name}/visual", type=mujoco.mjtGeom.mjGEOM_MESH,
                  meshname=meshes[key], pos=pos, quat=quat, group=VISUAL_GROUP, contype=0,
                  conaffinity=0, material=f"arena/{solid.material}")


def _add_light(spec: mujoco.MjSpec, lp: LightPlacement, info: LightInfo, shadows: bool) -> None:
    kind = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL if lp.directional else mujoco.mjtLightType.mjLIGHT_SPOT
    light = spec.worldbody.add_light(name=lp.name, pos=list(lp.pos), dir=list(lp.dir), type=kind,
                                     castshadow=shadows, diffuse=list(info.diffuse),
                                     specular=list(info.specular), ambient=[0.0, 0.0, 0.0])
    if not lp.directional:
        light.cutoff, light.exponent, light.attenuation = SPOT_CUTOFF, 1.0, list(SPOT_ATTENUATION)
