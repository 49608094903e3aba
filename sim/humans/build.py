"""Adding one person (mocap bodies, textured meshes, collision geom) to an MjSpec."""
from __future__ import annotations

import mujoco
import numpy as np

from mpf.types import Pose2D
from sim.humans.body import HIP_Z, BodyDims
from sim.humans.config import Appearance, PersonConfig
from sim.humans.figure import (COLLISION_BODY, JACKET_FLAG, JACKET_SUFFIX, mocap_bodies, parts,
                               prefix, segment_poses, world_poses)
from sim.humans.gait import Gait

VISUAL = dict(group=2, contype=0, conaffinity=0)
COLLISION = dict(group=3, contype=2, conaffinity=0)
CAPSULE_RADIUS = 0.4   # collision capsule radius / shoulder width (mesh figure)


def collision_radius(body: str, shoulder_width: float) -> float:
    """Radius (m) of a person's collision cylinder (``body`` cylinder) or capsule (mesh)."""
    return 0.5 * shoulder_width if body == "cylinder" else CAPSULE_RADIUS * shoulder_width


def _material(spec: mujoco.MjSpec, name: str, image: np.ndarray) -> None:
    tex = spec.add_texture(name=name, type=mujoco.mjtTexture.mjTEXTURE_2D,
                           width=image.shape[1], height=image.shape[0], nchannel=3)
    tex.data = np.ascontiguousarray(image).tobytes()
    mat = spec.add_material(name=name)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = name


def add_person(spec: mujoco.MjSpec, cfg: PersonConfig, appearance: Appearance) -> None:
    """Add person ``cfg`` (resolved: no Uniform left) with its final ``appearance``
    (look-alikes already derived) to ``spec``, standing at its start pose.

    Visual geoms: group 2, no contacts; one collision geom: group 3, contype 2,
    conaffinity 0, on the root / torso body. All names start with person/<name>/.
    """
    pre = prefix(cfg.name)
    dims = BodyDims(float(cfg.height), float(cfg.shoulder_width))
    start = Pose2D(float(cfg.start.x), float(cfg.start.y), float(cfg.start.yaw))
    poses = world_poses(segment_poses(cfg.body, Gait(dims)), start)
    bodies = {}
    for name in mocap_bodies(cfg.body):
        pos, quat = poses[name]
        bodies[name] = spec.worldbody.add_body(name=pre + name, mocap=True, pos=pos, quat=quat)
    worn = appearance.jacket is not None and appearance.jacket_on
    for part in parts(cfg.body, dims, appearance):
        name = pre + part.name
        _material(spec, name, part.texture)
        material = name
        if part.jacket_texture is not None:
            _material(spec, name + JACKET_SUFFIX, part.jacket_texture)
            material = name + JACKET_SUFFIX if worn else name
        spec.add_mesh(name=name, uservert=part.mesh.vertices.ravel().tolist(),
                      userface=part.mesh.faces.ravel().tolist(),
                      usertexcoord=part.mesh.visual.uv.ravel().tolist())
        bodies[part.body].add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_MESH, meshname=name,
                                   material=material, **VISUAL)
    height = dims.height
    carrier = bodies[COLLISION_BODY[cfg.body]]
    if cfg.body == "cylinder":
        carrier.add_geom(name=pre + "collision", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                         size=[collision_radius(cfg.body, dims.shoulder_width), 0.5 * height, 0.0],
                         pos=[0.0, 0.0, 0.5 * height], **COLLISION)
    else:
        radius = collision_radius(cfg.body, dims.shoulder_width)
        carrier.add_geom(name=pre + "collision", type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                         size=[radius, 0.5 * height - radius, 0.0],
                         pos=[0.0, 0.0, 0.5 * height - dims.h(HIP_Z)], **COLLISION)
    spec.add_numeric(name=pre + JACKET_FLAG, data=[float(worn)])
