"""World composition: arena + Dingo + camera + people -> one MjSpec -> MjModel, and the
named accessors over it. Raw MuJoCo indexing of the whole world lives here (the robot
and the people keep theirs in their own modules)."""
from __future__ import annotations

import math

import mujoco
import numpy as np

from mpf.camera import CameraModel
from mpf.configio import ConfigError
from mpf.tracker.geometry import odom_to_base, rotation2d
from mpf.types import Pose2D
from sim.arenas import ArenaLayout, build_arena, light_scale_at, set_light_scale
from sim.base_controller import DingoBase
from sim.camera import CAMERA_NAME, add_camera
from sim.groundtruth import CameraPose
from sim.humans import Person, add_person, derive_lookalike
from sim.humans.config import JacketEvent
from sim.humans.crowd import Crowd
from sim.robot import BASE_LINK_BODY, CAMERA_LINK_BODY, add_dingo, camera_mount
from sim.scenario import Scenario, check_geometry, corner_cuts

NEAR_CLIP = 0.02
"""Near clipping distance of the camera (m): a person 0.3 m away is still rendered."""


def person_appearances(scenario: Scenario, rng: np.random.Generator) -> dict:
    """Final appearance per person name, look-alikes derived from their originals."""
    by_name = {p.name: p for p in scenario.people}
    done: dict = {}

    def appearance_of(name: str):
        if name not in done:
            person = by_name[name]
            if person.like is None:
                done[name] = person.appearance
            else:
                done[name] = derive_lookalike(appearance_of(person.like), person.similarity, rng)
        return done[name]

    for person in scenario.people:
        appearance_of(person.name)
    return done


def check_jackets(scenario: Scenario, appearances: dict, source: str) -> None:
    """ConfigError for a person with jacket events whose final clothes have no jacket."""
    for i, person in enumerate(scenario.people):
        if appearances[person.name].jacket is None and any(isinstance(e, JacketEvent) for e in person.events):
            whose = f"the clothes she takes from {person.like!r} have none" if person.like \
                else "appearance.jacket is null"
            raise ConfigError(source, f"people[{i}].events", f"jacket events need a jacket; {whose}")


class World:
    """A compiled scene and its runtime parts. ``scenario`` must be resolved (no Uniform)."""

    def __init__(self, scenario: Scenario, source: str, seed: int):
        self.scenario = scenario
        rng = np.random.default_rng([seed, 0xA99])
        self.appearances = person_appearances(scenario, rng)  # name -> resolved clothes
        check_jackets(scenario, self.appearances, source)
        spec = mujoco.MjSpec()
        spec.modelname = "mpf_world"
        spec.option.timestep = scenario.physics.timestep
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        self.layout: ArenaLayout = build_arena(spec, scenario.arena)
        check_geometry(scenario, self.layout, source)
        add_dingo(spec, scenario.robot)
        add_camera(spec, CAMERA_LINK_BODY, scenario.camera)
        for person in scenario.people:
            add_person(spec, person, self.appearances[person.name])
        self.model = spec.compile()
        # MuJoCo's near clip is znear * extent: keep it at NEAR_CLIP metres, not tens of cm
        self.model.vis.map.znear = NEAR_CLIP / self.model.stat.extent
        self.data = mujoco.MjData(self.model)
        mujoco.mj_forward(self.model, self.data)
        self.robot = DingoBase(self.model, self.data, scenario.robot)
        robot_radius = float(np.linalg.norm(self.robot.footprint_polygon(Pose2D(0.0, 0.0, 0.0)), axis=1).max())
        self.crowd = Crowd(scenario.people, robot_radius, self.layout.obstacles,
                           corner_cuts(scenario, self.layout))
        self.people = [Person(self.model, self.data, p, m) for p, m in zip(scenario.people, self.crowd.motions)]
        self.names = [p.name for p in scenario.people]
        self.target_index = self.names.index(scenario.follow.target)
        self.camera = CameraModel(scenario.camera.intrinsics(), camera_mount(scenario.robot))
        self._camera_id = self.model.camera(CAMERA_NAME).id
        self.geom_to_person = np.full(self.model.ngeom, -1, np.int64)
        for index, person in enumerate(self.people):
            self.geom_to_person[person.geom_ids()] = index
        self._person_of_geom = np.full(self.model.ngeom, -1, np.int64)  # collision geoms only
        for index, person in enumerate(self.people):
            self._person_of_geom[person.collision_geom_ids()] = index
        base_root = self.model.body_rootid[self.model.body(BASE_LINK_BODY).id]
        self._is_robot = self.model.body_rootid[self.model.geom_bodyid] == base_root
        self._is_obstacle = np.array([self.model.geom(g).name.startswith("arena/")
                                      and self.model.geom_type[g] != mujoco.mjtGeom.mjGEOM_PLANE
                                      for g in range(self.model.ngeom)])
        self._light_scale = 1.0
        self.update_people()

    @property
    def time(self) -> float:
        return float(self.data.time)

    def update_people(self, visual: bool = True) -> None:
        """Move every person to her pose at the current sim time (scripted, or steered
        around the robot and the others: sim.humans.crowd), and set the arena lights to
        their scheduled level (``arena.lighting.changes``). ``visual`` False moves only
        the bodies the physics sees (``sim.humans.Person.update``): enough between renders."""
        pose, v, _ = self.robot.ground_truth()
        self.crowd.advance(self.time, pose.x, pose.y, v * math.cos(pose.yaw), v * math.sin(pose.yaw))
        for person in self.people:
            person.update(self.time, visual)
        scale = light_scale_at(self.scenario.arena.lighting.changes, self.time)
        if scale != self._light_scale:
            set_light_scale(self.model, self.layout, scale)
            self._light_scale = scale

    def pose_limbs(self) -> None:
        """Pose every person's limbs as of the last ``update_people`` (for a render after
        updates with ``visual=False``)."""
        for person in self.people:
            person.pose_limbs()

    @property
    def light_scale(self) -> float:
        """Current light level relative to the arena's base lighting."""
        return self._light_scale

    def step(self, n: int) -> None:
        """Advance physics by ``n`` timesteps (people keep their last pose meanwhile)."""
        if n > 0:
            mujoco.mj_step(self.model, self.data, nstep=n)

    def touching(self) -> tuple[set[int], bool]:
        """(indices of the people touching the robot, whether it touches a wall or furniture)."""
        pairs = self.data.contact.geom[: self.data.ncon]
        if len(pairs) == 0:
            return set(), False
        robot_first = self._is_robot[pairs[:, 0]]
        robot_second = self._is_robot[pairs[:, 1]]
        other = np.where(robot_first, pairs[:, 1], pairs[:, 0])[robot_first ^ robot_second]
        people = self._person_of_geom[other]
        return set(people[people >= 0].tolist()), bool(self._is_obstacle[other].any())

    def target_in_base(self) -> tuple[np.ndarray, np.ndarray]:
        """The target's true (2,) position (m) and (2,) velocity (m/s) in base_link now."""
        robot, _, _ = self.robot.ground_truth()
        target = self.people[self.target_index]
        pose = target.pose()
        position = odom_to_base(np.array([pose.x, pose.y]), robot)[0]
        return position, rotation2d(robot.yaw).T @ np.asarray(target.velocity())

    def people_xy(self) -> np.ndarray:
        """(P, 2) world positions of the people (m)."""
        return np.array([[p.pose().x, p.pose().y] for p in self.people]).reshape(-1, 2)

    def people_velocity(self) -> np.ndarray:
        """(P, 2) world velocities of the people (m/s)."""
        return np.array([p.velocity() for p in self.people]).reshape(-1, 2)

    def camera_pose(self) -> CameraPose:
        """World pose of the camera's optical frame now."""
        return CameraPose.from_mujoco(self.data.cam_xpos[self._camera_id],
                                      self.data.cam_xmat[self._camera_id])

    def warnings(self) -> dict[str, int]:
        """MuJoCo warning counters that fired (name -> count)."""
        out = {}
        for i, w in enumerate(self.data.warning):
            if w.number > 0:
                out[mujoco.mjtWarning(i).name] = int(w.number)
        return out
