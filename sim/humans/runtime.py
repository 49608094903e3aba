"""Runtime of one person in a compiled model: scripted motion -> gait -> mocap poses."""
from __future__ import annotations

import mujoco
import numpy as np

from mpf.types import Pose2D
from sim.humans.body import BodyDims
from sim.humans.config import JacketEvent, PersonConfig
from sim.humans.figure import (COLLISION_BODY, JACKET_FLAG, JACKET_SUFFIX, collision_pose, keypoints,
                               mocap_bodies, prefix, segment_poses, to_world, world_poses)
from sim.humans.gait import Gait
from sim.humans.motion import path_points

VISUAL_GROUP, COLLISION_GROUP = 2, 3


def jacket_worn(initial: bool, events, t: float) -> bool:
    """Jacket state at time ``t`` (s): the latest jacket event at or before t, else
    ``initial``."""
    worn, latest = initial, -np.inf
    for e in events:
        if isinstance(e, JacketEvent) and latest <= float(e.at) <= t:
            worn, latest = e.jacket, float(e.at)
    return worn


class Person:
    """Drives the mocap bodies of person ``cfg`` (resolved config) in ``model``/``data``
    from her planar ``motion`` (a MotionModel, or sim.humans.crowd's SteeredMotion).

    Call ``update(t)`` every control tick after the motion has advanced to ``t``
    (``visual=False`` between renders); the accessors read the state of the last update
    (the start pose before the first).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, cfg: PersonConfig, motion):
        self.cfg = cfg
        self._model, self._data = model, data
        self._dims = BodyDims(float(cfg.height), float(cfg.shoulder_width))
        self.motion = motion
        self._gait = Gait(self._dims)
        self._t = 0.0
        pre = prefix(cfg.name)
        names = mocap_bodies(cfg.body)
        body_ids = {n: model.body(pre + n).id for n in names}
        self._mocap = {n: int(model.body_mocapid[b]) for n, b in body_ids.items()}
        mine = np.isin(model.geom_bodyid, list(body_ids.values()))
        self._visual = np.flatnonzero(mine & (model.geom_group == VISUAL_GROUP))
        self._collision = np.flatnonzero(mine & (model.geom_group == COLLISION_GROUP))
        mocap_of_body = {b: self._mocap[n] for n, b in body_ids.items()}
        self._part_mocap = [mocap_of_body[int(model.geom_bodyid[g])] for g in self._visual]
        self._part_local = [self._local_vertices(g) for g in self._visual]
        self._switch = []  # (geom id, regular material id, jacket material id)
        for g in self._visual:
            geom_name = model.geom(int(g)).name
            material = mujoco.mjtObj.mjOBJ_MATERIAL
            jacket = mujoco.mj_name2id(model, material, geom_name + JACKET_SUFFIX)
            if jacket >= 0:
                regular = mujoco.mj_name2id(model, material, geom_name)
                self._switch.append((int(g), regular, jacket))
        self._jacket_initial = bool(model.numeric(pre + JACKET_FLAG).data[0])
        self._jacket = None
        self._place(0.0)

    def _local_vertices(self, geom: int) -> np.ndarray:
        """(N, 3) vertices of a mesh geom in its body frame (m)."""
        m = self._model
        mesh = int(m.geom_dataid[geom])
        start, count = m.mesh_vertadr[mesh], m.mesh_vertnum[mesh]
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, m.geom_quat[geom])
        return m.geom_pos[geom] + m.mesh_vert[start:start + count] @ rot.reshape(3, 3).T

    def _place(self, t: float, visual: bool = True) -> None:
        if visual:
            self._segments = segment_poses(self.cfg.body, self._gait)  # kept for keypoints_world
            for name, (pos, quat) in world_poses(self._segments, self.pose()).items():
                self._data.mocap_pos[self._mocap[name]] = pos
                self._data.mocap_quat[self._mocap[name]] = quat
        else:
            self._segments = None
            mocap = self._mocap[COLLISION_BODY[self.cfg.body]]
            self._data.mocap_pos[mocap], self._data.mocap_quat[mocap] = collision_pose(
                self.cfg.body, self._gait, self.pose())
        worn = jacket_worn(self._jacket_initial, self.cfg.events, t)
        if worn != self._jacket:
            for geom, regular, jacket in self._switch:
                self._model.geom_matid[geom] = jacket if worn else regular
            self._jacket = worn

    def update(self, t: float, visual: bool = True) -> None:
        """Take the motion's state at episode time ``t`` (s): step the gait and write the
        mocap poses and the jacket material. ``visual`` False poses only the body that
        carries the collision geom (what the physics sees; the limbs keep their last
        pose until the next visual update, before a render)."""
        self._gait.advance(self.motion.state.speed, t - self._t)
        self._t = t
        self._place(t, visual)

    def pose_limbs(self) -> None:
        """Pose every limb at the gait state of the last update (before a render that
        follows updates with ``visual=False``); moves nothing in time."""
        self._place(self._t)

    def pose(self) -> Pose2D:
        """Planar pose (world: m, rad)."""
        return self.motion.state.pose

    def velocity(self) -> np.ndarray:
        """(2,) world velocity (m/s)."""
        s = self.motion.state
        return np.array([s.vx, s.vy])

    def jacket_on(self) -> bool:
        """Whether the jacket is currently worn."""
        return bool(self._jacket)

    def geom_ids(self) -> np.ndarray:
        """(G,) int ids of all visual geoms of this person (for segmentation)."""
        return self._visual.copy()

    def collision_geom_ids(self) -> np.ndarray:
        """(C,) int ids of this person's collision geoms."""
        return self._collision.copy()

    def convex_parts_world(self) -> list[np.ndarray]:
        """World vertices (N_i, 3) (m) of each (near-convex) visual part at the current
        mocap pose, in ``geom_ids()`` order."""
        out = []
        for mocap, local in zip(self._part_mocap, self._part_local):
            rot = np.empty(9)
            mujoco.mju_quat2Mat(rot, self._data.mocap_quat[mocap])
            out.append(self._data.mocap_pos[mocap] + local @ rot.reshape(3, 3).T)
        return out

    def keypoints_world(self) -> np.ndarray:
        """(3, 3) world positions (m) of neck, left ankle, right ankle."""
        if self._segments is None:  # posed for the physics only since the gait moved
            self._segments = segment_poses(self.cfg.body, self._gait)
        local = keypoints(self.cfg.body, self._dims, self._segments)
        pose = self.pose()
        return np.array([to_world(pose, p, np.eye(3))[0] for p in local])

    def path_points(self) -> np.ndarray:
        """(K, 2) start position and ``to`` waypoints (m, world)."""
        return path_points(self.cfg)
