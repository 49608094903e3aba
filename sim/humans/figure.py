"""The visual parts of a person: body-local meshes and their textures, per body kind.

``cylinder``: one textured vertical cylinder on the mocap body ``root`` (origin on the
floor). ``mesh``: an articulated figure on the mocap bodies of ``gait.MOCAP_BODIES``.
Parts whose look changes with the jacket carry a second texture.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np
import trimesh

from mpf.types import Pose2D

from sim.humans import body as B
from sim.humans import textures as T
from sim.humans.config import Appearance
from sim.humans.gait import MOCAP_BODIES, Gait
from sim.humans.meshes import block, lathe

Kind = Literal["cylinder", "mesh"]
CYLINDER_SEGMENTS = 16
LIMB_SEGMENTS = 10
HEAD_SEGMENTS = 12
TORSO_SEGMENTS = 14
FACE_WINDOW = 0.14           # m, face width on the cylinder
FACE_FRACTION = 0.4          # face width / head circumference
SLEEVE = 0.45                # short sleeve length / upper-arm length
JACKET_HEM_Z = 0.52          # jacket hem height / H
EYE_Z = 0.936                # eye height / H
HAIRLINE_Z = 0.975           # top of the face band / H


@dataclass(frozen=True)
class Part:
    """One visual geom: ``mesh`` in the frame of mocap body ``body``; ``texture`` and,
    for jacket-dependent parts, ``jacket_texture`` are (H, W, 3) uint8."""

    name: str
    body: str
    mesh: trimesh.Trimesh
    texture: np.ndarray
    jacket_texture: np.ndarray | None = None


def prefix(person: str) -> str:
    """Prefix of every MuJoCo name belonging to ``person``."""
    return f"person/{person}/"


JACKET_SUFFIX = "/jacket"
"""Material name suffix of a part's jacket variant (material ``<geom name>/jacket``)."""
JACKET_FLAG = "jacket_on"
"""Name (after the prefix) of the model numeric holding the jacket state at t = 0."""


def mocap_bodies(kind: Kind) -> tuple[str, ...]:
    """Names (without prefix) of the mocap bodies of a body kind."""
    return ("root",) if kind == "cylinder" else MOCAP_BODIES


def segment_poses(kind: Kind, gait: Gait) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Person-frame pose of each mocap body: name -> ((3,) m, (3, 3))."""
    if kind == "cylinder":
        return {"root": (np.zeros(3), np.eye(3))}
    return gait.segment_poses()


def to_world(pose: Pose2D, pos: np.ndarray, rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Person-frame position (3,) / rotation (3, 3) -> world, for a person at ``pose``."""
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    yaw = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return np.array([pose.x, pose.y, 0.0]) + yaw @ pos, yaw @ rot


def world_poses(segments: dict[str, tuple[np.ndarray, np.ndarray]],
                pose: Pose2D) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """World pose of each mocap body from its ``segment_poses`` entry, for a person at
    ``pose``: name -> ((3,) position m, (4,) quaternion wxyz)."""
    return {name: _world_quat(pose, pos, rot) for name, (pos, rot) in segments.items()}


COLLISION_BODY = {"cylinder": "root", "mesh": "torso"}
"""The mocap body that carries a person's collision geom, per body kind."""


def collision_pose(kind: Kind, gait: Gait, pose: Pose2D) -> tuple[np.ndarray, np.ndarray]:
    """World pose of the ``COLLISION_BODY`` alone, as ``world_poses`` gives it (same
    floats) without posing the limbs: ((3,) position m, (4,) quaternion wxyz)."""
    local = np.zeros(3) if kind == "cylinder" else gait.pelvis()
    return _world_quat(pose, local, np.eye(3))


def _world_quat(pose: Pose2D, pos: np.ndarray, rot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    wpos, wrot = to_world(pose, pos, rot)
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, wrot.ravel())
    return wpos, quat


def keypoints(kind: Kind, dims: B.BodyDims,
              poses: dict[str, tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    """(3, 3) person-frame neck, left ankle, right ankle (m)."""
    if kind == "cylinder":
        return np.array([[0.0, 0.0, dims.h(B.SHOULDER_Z)],
                         [0.0, dims.hip_y, dims.h(B.ANKLE_Z)],
                         [0.0, -dims.hip_y, dims.h(B.ANKLE_Z)]])

    def at(name: str, local) -> np.ndarray:
        pos, rot = poses[name]
        return pos + rot @ np.asarray(local)
    return np.array([at("torso", [0.0, 0.0, dims.h(B.SHOULDER_Z - B.HIP_Z)]),
                     at("shin_l", [0.0, 0.0, -dims.h(B.SHANK)]),
                     at("shin_r", [0.0, 0.0, -dims.h(B.SHANK)])])


def parts(kind: Kind, dims: B.BodyDims, look: Appearance) -> list[Part]:
    """All visual parts of a person; jacket textures only when ``look.jacket`` is set."""
    return _cylinder(dims, look) if kind == "cylinder" else _articulated(dims, look)


def _circumference(a: float, b: float) -> float:
    """Perimeter of an ellipse with semi-axes a, b (m; Ramanujan)."""
    return math.pi * (3 * (a + b) - math.sqrt((3 * a + b) * (a + 3 * b)))


def _head_bands(dims: B.BodyDims, look: Appearance, bottom: float, face_width: float) -> list:
    """Texture bands from height ``bottom`` (/ H) to the top of the head: neck skin,
    a face band (eyes at EYE_Z, hair around a ``face_width`` m wide face), hair on top."""
    hair = None if look.hair == "none" else look.hair_colour
    face_bottom, face_top = 2 * EYE_Z - HAIRLINE_Z, HAIRLINE_Z
    return [(dims.h(face_bottom - bottom), T.solid(look.skin)),
            (dims.h(face_top - face_bottom), T.face(look.skin, hair, face_width)),
            (dims.h(1.0 - face_top), T.solid(look.skin if hair is None else hair))]


def _cylinder(dims: B.BodyDims, look: Appearance) -> list[Part]:
    r = 0.5 * dims.shoulder_width
    mesh = lathe([0.0, dims.height], [r, r], [r, r], CYLINDER_SEGMENTS)
    circ = 2 * math.pi * r
    feet = [(dims.h(B.ANKLE_Z), T.solid(look.shoes))]
    head = _head_bands(dims, look, B.SHOULDER_Z, FACE_WINDOW)
    normal = T.texture(circ, feet + [(dims.h(B.WAIST_Z - B.ANKLE_Z), T.solid(look.bottom)),
                                     (dims.h(B.SHOULDER_Z - B.WAIST_Z), T.shirt(look))] + head)
    jacket = None if look.jacket is None else T.texture(
        circ, feet + [(dims.h(JACKET_HEM_Z - B.ANKLE_Z), T.solid(look.bottom)),
                      (dims.h(B.SHOULDER_Z - JACKET_HEM_Z), T.jacket(look.jacket))] + head)
    return [Part("body", "root", mesh, normal, jacket)]


def _articulated(dims: B.BodyDims, look: Appearance) -> list[Part]:
    h = dims.h
    out = [_torso(dims, look), _head(dims, look)]
    out += _hair(dims, look)
    if look.bag is not None:
        depth = 0.5 * h(B.CHEST_DEPTH)
        out.append(Part("bag", "torso", block([-depth - 0.06, 0.0, h(0.69 - B.HIP_Z)],
                                              [0.07, 0.6 * (dims.shoulder_y - h(0.013)),
                                               h(0.11)]),
                        T.texture(0.5, [(h(0.22), T.solid(look.bag))])))
    for side in ("l", "r"):
        out += _arm(dims, look, side) + _leg(dims, look, side)
    return out


def _torso(dims: B.BodyDims, look: Appearance) -> Part:
    h = dims.h
    depth = 0.5 * h(B.CHEST_DEPTH)
    chest = dims.shoulder_y - 0.5 * h(B.UPPER_ARM_RADIUS)
    hips = 0.5 * B.HIP_TO_SHOULDER_WIDTH * dims.shoulder_width
    rings = np.array([  # height / H, half-depth m, half-width m
        [0.470, 0.80 * depth, 0.75 * hips], [B.HIP_Z, 0.85 * depth, hips],
        [B.WAIST_Z, 0.80 * depth, 0.85 * chest], [0.700, 0.95 * depth, 0.95 * chest],
        [0.760, depth, chest], [0.800, 0.90 * depth, chest],
        [B.SHOULDER_Z, 0.60 * depth, 0.80 * chest]])
    bottom, top = 0.460, 0.835
    mesh = lathe(h(rings[:, 0] - B.HIP_Z), rings[:, 1], rings[:, 2], TORSO_SEGMENTS,
                 z_bottom=h(bottom - B.HIP_Z), z_top=h(top - B.HIP_Z))
    circ = _circumference(depth, chest)
    normal = T.texture(circ, [(h(B.WAIST_Z - bottom), T.solid(look.bottom)),
                              (h(top - B.WAIST_Z), T.shirt(look))])
    jacket = None if look.jacket is None else T.texture(
        circ, [(h(JACKET_HEM_Z - bottom), T.solid(look.bottom)),
               (h(top - JACKET_HEM_Z), T.jacket(look.jacket))])
    return Part("torso", "torso", mesh, normal, jacket)


def _head(dims: B.BodyDims, look: Appearance) -> Part:
    h = dims.h
    depth, breadth, neck = 0.5 * h(B.HEAD_DEPTH), 0.5 * h(B.HEAD_BREADTH), h(B.NECK_RADIUS)
    rings = np.array([[0.800, neck, neck], [0.865, neck, neck],
                      [0.882, 0.75 * depth, 0.80 * breadth], [0.900, 0.92 * depth, 0.93 * breadth],
                      [0.935, depth, breadth], [0.970, 0.90 * depth, 0.88 * breadth]])
    mesh = lathe(h(rings[:, 0] - B.HIP_Z), rings[:, 1], rings[:, 2], HEAD_SEGMENTS,
                 z_top=h(1.0 - B.HIP_Z))
    circ = _circumference(depth, breadth)
    tex = T.texture(circ, _head_bands(dims, look, 0.800, FACE_FRACTION * circ))
    return Part("head", "torso", mesh, tex)


def _hair(dims: B.BodyDims, look: Appearance) -> list[Part]:
    if look.hair == "none":
        return []
    h = dims.h
    depth, breadth = 0.5 * h(B.HEAD_DEPTH), 0.5 * h(B.HEAD_BREADTH)
    cap = lathe(h(np.array([HAIRLINE_Z, 0.990]) - B.HIP_Z), [0.95 * depth, 0.75 * depth],
                [0.93 * breadth, 0.72 * breadth], HEAD_SEGMENTS, z_top=h(1.008 - B.HIP_Z))
    cap.vertices[:, 0] -= 0.05 * depth
    tex = T.texture(_circumference(depth, breadth), [(h(0.1), T.solid(look.hair_colour))])
    out = [Part("hair", "torso", cap, tex)]
    if look.hair == "long":
        panel = block([-0.75 * depth, 0.0, h(0.885 - B.HIP_Z)],
                      [0.35 * depth, 0.95 * breadth, h(0.065)])
        out.append(Part("hair_long", "torso", panel,
                        T.texture(4 * breadth, [(h(0.13), T.solid(look.hair_colour))])))
    return out


def _arm(dims: B.BodyDims, look: Appearance, side: str) -> list[Part]:
    h = dims.h
    upper, lower, hand = h(B.UPPER_ARM), h(B.FOREARM), h(B.HAND)
    ru, rf, rw = h(B.UPPER_ARM_RADIUS), h(B.FOREARM_RADIUS), h(B.WRIST_RADIUS)
    top, bottom = ru, -upper - 0.3 * ru
    profile = [0.85 * ru, ru, 1.05 * ru, 0.8 * ru]
    arm = lathe([-upper, -0.5 * upper, 0.0, 0.6 * ru], profile, profile, LIMB_SEGMENTS,
                z_bottom=bottom, z_top=top)
    circ = 2 * math.pi * ru
    sleeve_look = (dataclasses.replace(look, top_pattern="plain")
                   if look.top_pattern == "logo" else look)  # the logo is on the chest only
    sleeve_z = -SLEEVE * upper
    normal = T.texture(circ, [(sleeve_z - bottom, T.solid(look.skin)),
                              (top - sleeve_z, T.shirt(sleeve_look))])
    jacket = None if look.jacket is None else T.texture(
        circ, [(top - bottom, T.solid(look.jacket))])
    fore_top, fore_bottom = 0.5 * rf, -lower - hand
    fore = lathe([-lower - 0.85 * hand, -lower - 0.55 * hand, -lower, -0.6 * lower, 0.0],
                 [0.15 * hand, 0.23 * hand, rw, 0.9 * rf, rf],
                 [0.4 * rw, 0.5 * rw, rw, 0.9 * rf, rf],
                 LIMB_SEGMENTS, z_bottom=fore_bottom, z_top=fore_top)
    fcirc = 2 * math.pi * rf
    fnormal = T.texture(fcirc, [(fore_top - fore_bottom, T.solid(look.skin))])
    fjacket = None if look.jacket is None else T.texture(
        fcirc, [(hand, T.solid(look.skin)), (fore_top + lower, T.solid(look.jacket))])
    return [Part("upper_arm_" + side, "upper_arm_" + side, arm, normal, jacket),
            Part("forearm_" + side, "forearm_" + side, fore, fnormal, fjacket)]


def _leg(dims: B.BodyDims, look: Appearance, side: str) -> list[Part]:
    h = dims.h
    thigh, shank = h(B.THIGH), h(B.SHANK)
    rt, rk, rc, ra = h(B.THIGH_RADIUS), h(B.KNEE_RADIUS), h(B.CALF_RADIUS), h(B.ANKLE_RADIUS)
    t_top, t_bottom = h(0.05), -thigh - 0.5 * rk
    thigh_mesh = lathe([-thigh, -0.5 * thigh, 0.0], [rk, 0.8 * rt, rt], [rk, 0.8 * rt, rt],
                       LIMB_SEGMENTS, z_bottom=t_bottom, z_top=t_top)
    s_top, s_bottom = 0.5 * rk, -shank - 0.5 * ra
    shin_mesh = lathe([-shank, -0.35 * shank, 0.0], [ra, rc, rk], [ra, rc, rk],
                      LIMB_SEGMENTS, z_bottom=s_bottom, z_top=s_top)
    foot_len, foot_half_h = h(B.FOOT_LENGTH), 0.5 * h(B.ANKLE_Z) + 0.005
    foot = block([0.25 * foot_len, 0.0, -shank - foot_half_h + 0.01],  # sole on the floor
                 [0.5 * foot_len, 0.5 * h(B.FOOT_WIDTH), foot_half_h])
    trousers = T.solid(look.bottom)
    return [
        Part("thigh_" + side, "thigh_" + side, thigh_mesh,
             T.texture(2 * math.pi * rt, [(t_top - t_bottom, trousers)])),
        Part("shin_" + side, "shin_" + side, shin_mesh,
             T.texture(2 * math.pi * rc, [(s_top - s_bottom, trousers)])),
        Part("foot_" + side, "shin_" + side, foot,
             T.texture(2 * foot_len, [(2 * foot_half_h, T.solid(look.shoes))])),
    ]
