"""A photo stage for re-ID data: one arena, a free-standing robot camera and K people.

The model is compiled once per set of people; every frame then moves the camera (a
mocap body at the Dingo's camera height, level, any heading) and the people (mocap
poses of a gait at a given speed and phase) without recompiling, sets the light
level, and renders RGB + segmentation with the scenes' camera and renderer. People
not in a frame stand far behind the camera, where nothing of them is rendered.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from mpf.types import Pose2D
from sim.arenas import ArenaConfig, ArenaLayout, build_arena, set_light_scale
from sim.camera import CAMERA_NAME, CameraConfig, add_camera
from sim.groundtruth import CameraPose, PersonView, label_image, outline, person_views
from sim.humans import Person, PersonConfig, add_person
from sim.humans.body import BodyDims
from sim.humans.config import StartPose
from sim.humans.figure import mocap_bodies, prefix, segment_poses, world_poses
from sim.humans.gait import Gait
from sim.humans.motion import MotionModel
from sim.reid_data.identities import Identity
from sim.robot import RobotConfig, add_dingo
from sim.world import NEAR_CLIP

CAMERA_BODY = "reid/camera_link"
HIDDEN_BEHIND = 40.0
"""Distance (m) behind the camera where the people not in the frame stand."""


@functools.cache
def camera_height(camera_height_above_base: float = RobotConfig().camera_height) -> float:
    """World height (m) of the Dingo's camera lens for a camera_link ``camera_height``
    above base_link (the robot resting on its wheels)."""
    spec = mujoco.MjSpec()
    add_dingo(spec, RobotConfig(camera_height=camera_height_above_base))
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    return float(data.xpos[model.body("dingo/camera_link").id][2])


@dataclass(frozen=True)
class Placement:
    """Where one of the stage's people stands in a frame.

    index : the person's index in the stage. pose : world pose (m, rad).
    speed : walking speed of the gait (m/s, 0 = standing). phase : gait phase (rad).
    """

    index: int
    pose: Pose2D
    speed: float = 0.0
    phase: float = 0.0


class Stage:
    """Arena ``arena`` with ``identities`` as people p0..p{K-1} and a movable camera."""

    def __init__(self, identities: list[Identity], arena: ArenaConfig,
                 camera: CameraConfig = CameraConfig()):
        self.identities = list(identities)
        self.camera_cfg = camera
        self.intrinsics = camera.intrinsics()
        spec = mujoco.MjSpec()
        spec.modelname = "reid_stage"
        self.layout: ArenaLayout = build_arena(spec, arena)
        self._height = camera_height()
        spec.worldbody.add_body(name=CAMERA_BODY, mocap=True, pos=[0.0, 0.0, self._height])
        add_camera(spec, CAMERA_BODY, camera)
        configs = [PersonConfig(name=f"p{i}", body=ident.body, height=ident.height,
                                shoulder_width=ident.shoulder_width, start=StartPose())
                   for i, ident in enumerate(self.identities)]
        for cfg, ident in zip(configs, self.identities):
            add_person(spec, cfg, ident.appearance)
        self.model = spec.compile()
        self.model.vis.map.znear = NEAR_CLIP / self.model.stat.extent
        self.data = mujoco.MjData(self.model)
        people = [Person(self.model, self.data, cfg, MotionModel(cfg)) for cfg in configs]  # posed directly
        self._people = people
        self._geom_to_person = np.full(self.model.ngeom, -1, np.int64)
        for i, person in enumerate(people):
            self._geom_to_person[person.geom_ids()] = i
        self._mocap = [{name: int(self.model.body(prefix(cfg.name) + name).mocapid[0])
                        for name in mocap_bodies(cfg.body)} for cfg in configs]
        self._gaits = [Gait(BodyDims(c.height, c.shoulder_width)) for c in configs]
        self._camera_mocap = int(self.model.body(CAMERA_BODY).mocapid[0])
        self._camera_id = self.model.camera(CAMERA_NAME).id
        self._renderer = _OneContextRenderer(self.model, camera)

    def close(self) -> None:
        self._renderer.close()

    def _set_person(self, index: int, pose: Pose2D, speed: float, phase: float) -> None:
        gait = self._gaits[index]
        gait.speed, gait.phase = speed, phase
        kind = self.identities[index].body
        for name, (pos, quat) in world_poses(segment_poses(kind, gait), pose).items():
            self.data.mocap_pos[self._mocap[index][name]] = pos
            self.data.mocap_quat[self._mocap[index][name]] = quat

    def shoot(self, camera: Pose2D, placements: list[Placement], light: float
              ) -> tuple[np.ndarray, list[PersonView]]:
        """Render one frame from a camera at ``camera`` (world x, y m; heading rad) with the
        placed people and the arena lights at ``light`` x their base level.

        Returns the (H, W, 3) uint8 RGB image and a PersonView per stage person (the
        people not placed have no box).
        """
        c, s = math.cos(camera.yaw), math.sin(camera.yaw)
        self.data.mocap_pos[self._camera_mocap] = [camera.x, camera.y, self._height]
        self.data.mocap_quat[self._camera_mocap] = [math.cos(camera.yaw / 2), 0.0, 0.0,
                                                    math.sin(camera.yaw / 2)]
        hidden = Pose2D(camera.x - HIDDEN_BEHIND * c, camera.y - HIDDEN_BEHIND * s, camera.yaw)
        placed = {p.index: p for p in placements}
        for i in range(len(self.identities)):
            p = placed.get(i)
            if p is None:
                self._set_person(i, hidden, 0.0, 0.0)
            else:
                self._set_person(i, p.pose, p.speed, p.phase)
        set_light_scale(self.model, self.layout, light)
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)
        rgb, geom_ids = self._renderer.render(self.data)
        labels = label_image(geom_ids, self._geom_to_person)
        pose = CameraPose.from_mujoco(self.data.cam_xpos[self._camera_id],
                                      self.data.cam_xmat[self._camera_id])
        shapes = [outline(p.convex_parts_world() if i in placed else [], pose, self.intrinsics)
                  for i, p in enumerate(self._people)]
        return rgb, person_views(labels, shapes, self.intrinsics)


class _OneContextRenderer:
    """RGB and segmentation renders of the stage camera from one GL context (the
    scenes' ``sim.camera.Renderer`` keeps two; a context costs about 0.7 s to make and a
    stage lives for only a few hundred frames). Same flags: no shadows, reflections or
    skybox; geom groups 0-2."""

    def __init__(self, model: mujoco.MjModel, cfg: CameraConfig):
        width, height = cfg.resolution
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, height)
        self._r = mujoco.Renderer(model, height, width)
        for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION,
                     mujoco.mjtRndFlag.mjRND_SKYBOX):
            self._r.scene.flags[flag] = False
        self._camera = model.camera(CAMERA_NAME).id
        self._options = mujoco.MjvOption()

    def render(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """(H, W, 3) uint8 RGB and (H, W) int32 geom ids (-1 = background or non-geom)."""
        r = self._r
        r.update_scene(data, self._camera, self._options)
        rgb = r.render().copy()
        r.enable_segmentation_rendering()
        try:
            r.update_scene(data, self._camera, self._options)
            seg = r.render()
        finally:
            r.disable_segmentation_rendering()
        geom = np.where(seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM), seg[..., 0], -1)
        return rgb, geom.astype(np.int32)

    def close(self) -> None:
        self._r.close()
