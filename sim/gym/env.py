"""PersonFollowingEnv: a Gymnasium env over one scenario of the simulator.

One step is one camera frame: the action (a base command) is sent when a frame is
observed and holds until the next one. ``image`` and ``pipeline`` modes run SimRobot
(rendering, effects, latency: a step ends when the next frame is delivered) through the
robot node's follow loop (``mpf.follow_loop.FollowLoop`` via ``sim.runner.closed_loop``:
the action is the follower's command, gated by the robot's SafetyGuard at the node's
tick rate; in ``pipeline`` mode the pipeline runs on each frame for the observation);
``state`` mode steps a world without any rendering (FrameClock: a step ends at the
next frame time): by default the kinematic world (sim.kinematic, no MuJoCo stepping),
or with ``physics="mujoco"`` the MuJoCo world. The target counts as in view when its
delivered frame shows any of it (image, pipeline) or by 2-D geometry (state: field of
view, range and occlusion, sim.kinematic.visibility). Reward terms: sim.gym.reward.
"""
from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import error, spaces

from mpf.backends.ros.config import RobotNodeConfig
from mpf.follow_loop import FollowLoop
from mpf.pipeline import PipelineConfig, PipelineOutput
from mpf.reid.state_machine import ReidState
from mpf.types import Command, Detection, Frame, Odometry
from mpf.variants import variant_config
from sim.backend import SimRobot
from sim.camera import Renderer
from sim.episode import sim_follow_loop
from sim.runner import closed_loop, no_detections
from sim.gym.clock import FrameClock
from sim.gym.observations import (OBS_MODES, StateNoise, image_observation, observation_space,
                                  pipeline_observation, state_observation)
from sim.gym.reward import RewardConfig, StepOutcome, distance_error, reward_terms
from sim.kinematic import KinematicWorld
from sim.kinematic.visibility import TargetVisibility
from sim.scenario import builtin_names, load_scenario, resolve_scenario
from sim.view import DEFAULT_PORT
from sim.world import World

LOST_LIMIT = 5.0
"""Default time (s) the target may stay out of view before the episode terminates."""
PHYSICS = ("kinematic", "mujoco")


class ActionFollower:
    """The agent as the follow loop's follower: ``action`` is its command (zero while
    held); with a pipeline loop's follower, that pipeline runs on each frame."""

    def __init__(self, pipeline=None):
        self.pipeline = pipeline
        self.action = Command.zero()

    def step(self, frame: Frame, detections: list[Detection], now: float, odom: Odometry,
             hold: bool = False, detect_ms: float | None = None) -> PipelineOutput | None:
        if self.pipeline is None:
            return None
        return self.pipeline.step(frame, detections, now, odom, hold, detect_ms)

    def command(self, now: float, odom: Odometry, hold: bool = False) -> Command:
        return Command.zero() if hold else self.action


class PersonFollowingEnv(gym.Env):
    """Follow the scenario's target with base commands (v m/s, w rad/s).

    scenario : built-in scenario name (sim.scenario.builtin_names()) or a YAML path.
    obs_mode : "image", "pipeline" or "state" (spaces: sim.gym.observations).
    render_mode : None, "rgb_array" (the camera image) or "human": a live Foxglove view on
        ws://localhost:``view_port`` (sim.view.live; the ``[view]`` extra; image and
        pipeline modes), served from the first reset until ``close``.
    normalized_actions : actions in [-1, 1]^2 scaled to the robot's limits max_v, max_w;
        otherwise the action box is [-max_v, max_v] x [-max_w, max_w]. Actions are clipped
        to the box. Before the scenario's ``follow.start_after`` every command is zero.
    lost_limit : terminate once the target has been out of view longer than this (s).
    duration : episode length (s); default the scenario's ``duration``.
    noise : perception noise of the ``state`` observation.
    reward : weights of the reward terms.
    pipeline : variant name (mpf.variants) or PipelineConfig run in ``pipeline`` mode.
    physics : "kinematic" (state mode only; sim.kinematic, no MuJoCo stepping, no
        rendering) or "mujoco". Default: kinematic for ``state`` without a render_mode,
        mujoco otherwise.

    terminated: the robot touched a person, or the target was lost longer than
    ``lost_limit``; truncated: less than one frame interval of ``duration`` remains.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 15}

    def __init__(self, scenario: str = "default", obs_mode: str = "state", render_mode: str | None = None,
                 normalized_actions: bool = False, lost_limit: float = LOST_LIMIT,
                 duration: float | None = None, noise: StateNoise | None = None,
                 reward: RewardConfig | None = None, pipeline: str | PipelineConfig = "WIDTH_GRR",
                 physics: str | None = None, robot: RobotNodeConfig = RobotNodeConfig(),
                 view_port: int = DEFAULT_PORT):
        if obs_mode not in OBS_MODES:
            raise error.UnsupportedMode(f"obs_mode {obs_mode!r} is not allowed; allowed: {', '.join(OBS_MODES)}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise error.UnsupportedMode(f"render_mode {render_mode!r} is not allowed; allowed: None, "
                                        + ", ".join(self.metadata["render_modes"]))
        if physics is None:
            physics = "kinematic" if obs_mode == "state" and render_mode is None else "mujoco"
        if physics not in PHYSICS:
            raise error.Error(f"physics {physics!r} is not allowed; allowed: {', '.join(PHYSICS)}")
        if physics == "kinematic" and (obs_mode != "state" or render_mode is not None):
            raise error.Error(f"physics 'kinematic' renders nothing: it needs obs_mode 'state' and no "
                              f"render_mode (got {obs_mode!r}, {render_mode!r}); use physics 'mujoco'")
        if render_mode == "human" and obs_mode == "state":
            raise error.Error("render_mode 'human' serves the delivered frames: it needs obs_mode 'image' or "
                              "'pipeline'")
        self.physics = physics
        if scenario not in builtin_names() and not Path(scenario).is_file():
            raise error.Error(f"scenario {scenario!r} is not allowed; allowed: {', '.join(builtin_names())}, "
                              "or the path of a scenario YAML file")
        self._scenario, self._source = load_scenario(scenario)
        cam = self._scenario.camera
        self._duration = self._scenario.duration if duration is None else float(duration)
        first_step_end = (0.0 if obs_mode == "state" else cam.latency) + 1.0 / cam.fps
        if not (math.isfinite(self._duration) and self._duration >= first_step_end):
            raise error.Error(f"duration {duration!r} is not allowed; need at least {first_step_end:.3f} s "
                              "(one frame interval after the first frame)")
        self.obs_mode, self.render_mode = obs_mode, render_mode
        self.lost_limit = float(lost_limit)
        self._noise = noise or StateNoise()
        self._reward = reward or RewardConfig()
        self._robot = robot
        self._pipeline = None
        if obs_mode == "pipeline":
            self._pipeline = variant_config(pipeline) if isinstance(pipeline, str) else pipeline
        modes = [m for m in self.metadata["render_modes"] if obs_mode != "state" or m != "human"]
        self.metadata = {**self.metadata, "render_modes": modes, "render_fps": cam.fps}
        self._frame_dt, self._latency = 1.0 / cam.fps, cam.latency
        limits = self._scenario.robot.limits
        self._limits = (float(limits.max_v), float(limits.max_w))
        self._normalized = normalized_actions
        bound = np.ones(2, np.float32) if normalized_actions else np.array(self._limits, np.float32)
        self.action_space = spaces.Box(-bound, bound, dtype=np.float32)
        self._low, self._high = self.action_space.low.tolist(), self.action_space.high.tolist()
        self.observation_space = observation_space(obs_mode, cam.resolution)
        self.world: World | KinematicWorld | None = None
        self._clock: SimRobot | FrameClock | None = None
        self._renderer: Renderer | None = None
        self._view_port, self._view_server, self._view = view_port, None, None

    # ---- Gymnasium API ----

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """A new world from the scenario resolved with ``seed`` (default: drawn from the
        env's generator); the first observation is the first frame."""
        super().reset(seed=seed)
        episode_seed = seed if seed is not None else int(self.np_random.integers(2 ** 31 - 1))
        self._close_episode()
        scenario = resolve_scenario(self._scenario, episode_seed)
        world_class = KinematicWorld if self.physics == "kinematic" else World
        world = world_class(scenario, self._source, episode_seed)
        self.world = world
        if self.obs_mode == "state":
            self._clock = FrameClock(world, self._duration, self._on_tick)
            self._noise_rng = np.random.default_rng([episode_seed, 0x57A7E])
            self._visibility = TargetVisibility(scenario, world.layout, world.camera, world.target_index)
        else:
            self._clock = SimRobot(world, episode_seed, self._duration, self._on_tick, self._robot.rate)
            if self._pipeline is None:
                follower, detect = ActionFollower(), no_detections
            else:
                piped, detect = sim_follow_loop(world, episode_seed, self._pipeline, self._robot)
                follower = ActionFollower(piped.follower)
            self._loop = loop = FollowLoop(follower, self._robot.safety)
            if self.render_mode == "human":
                self._view = self._live_view(world)
            self._events = closed_loop(self._clock, loop, detect, scenario.follow.start_after)
        self._reid_state = ReidState.INITIAL
        self._touched = [False, False]
        self._lost_seconds = 0.0
        self._visible = False
        if not self._next_frame():
            raise error.Error(f"no camera frame was delivered within {self._duration} s")
        position, velocity = world.target_in_base()
        self._error = distance_error(position, world.scenario.follow.distance)
        info = {"time": world.time, "episode_seed": episode_seed, "target_in_view": self._visible}
        return self._observe(position, velocity), info

    def step(self, action):
        if self._clock is None:
            raise error.ResetNeeded("call reset() before step()")
        world = self.world
        follow = world.scenario.follow
        start = world.time
        holding = start < follow.start_after
        if isinstance(self._clock, FrameClock):
            self._clock.send(Command.zero() if holding else self._command(action))
        else:
            self._loop.follower.action = self._command(action)
            self._clock.send(self._loop.tick(start)[0])
        self._touched = touched = [False, False]
        arrived = self._next_frame()
        now = world.time
        dt = now - start
        position, velocity = world.target_in_base()
        (x, y), velocity = position.tolist(), velocity.tolist()
        visible = self._visible
        self._lost_seconds = lost = 0.0 if visible else self._lost_seconds + dt
        outcome = StepOutcome(dt, (x, y), self._error, touched[0], touched[1], visible)
        terms = reward_terms(self._reward, follow.distance, outcome)
        self._error = distance_error((x, y), follow.distance)
        reward = float(sum(terms.values()))
        terminated = touched[0] or lost > self.lost_limit
        truncated = not arrived or self._next_frame_time() > self._duration
        info = {"time": now, "reward_terms": terms, "reward": reward,
                "distance": abs(complex(x, y)), "bearing": math.atan2(y, x),  # libm hypot, as np.hypot
                "target_in_view": visible, "lost_seconds": lost,
                "touched_person": touched[0], "touched_obstacle": touched[1], "holding": holding}
        return self._observe((x, y), velocity), reward, terminated, truncated, info

    def render(self):
        """The camera image (H, W, 3) uint8: the latest delivered frame, or in state mode
        a frame rendered now (no effects); None without render_mode and in "human" mode
        (its view is served as the episode runs)."""
        if self.render_mode == "human":
            return None
        if self.render_mode is None:
            gym.logger.warn("render() needs render_mode='rgb_array' at construction")
            return None
        if self.world is None:
            raise error.ResetNeeded("call reset() before render()")
        if self.obs_mode != "state":
            return self._image.copy()
        world = self.world
        if self._renderer is None:
            self._renderer = Renderer(world.model, world.scenario.camera, world.scenario.arena.lighting.shadows)
        world.pose_limbs()
        mujoco.mj_kinematics(world.model, world.data)
        mujoco.mj_camlight(world.model, world.data)
        return self._renderer.render_rgb(world.data)

    def close(self) -> None:
        """Release the renderers and stop the live view's server; safe to call twice."""
        self._close_episode()
        if self._view_server is not None:
            self._view_server.stop()
            self._view_server = None
        super().close()

    # ---- internals ----

    def _close_episode(self) -> None:
        if isinstance(self._clock, SimRobot):
            self._clock.close()
        if self._renderer is not None:
            self._renderer.close()
        self._clock, self._renderer, self._view = None, None, None

    def _live_view(self, world: World):
        """The episode's live view on the env's server (started at the first reset)."""
        from sim.view.live import LiveView, ViewServer

        if self._view_server is None:
            self._view_server = ViewServer(self._view_port)
        return LiveView(world, self._view_server)

    def _command(self, action) -> Command:
        """The action clipped to the action box (as np.clip: NaN stays NaN), scaled when normalized."""
        if type(action) is np.ndarray and action.shape == (2,) and action.dtype.char in "efd":  # float16/32/64
            v, w = action.tolist()  # exact Python floats, without the float64 copy
        else:
            v, w = np.asarray(action, np.float64).reshape(2).tolist()
        (v_low, w_low), (v_high, w_high) = self._low, self._high
        v, w = min(max(v, v_low), v_high), min(max(w, w_low), w_high)
        if self._normalized:
            v, w = v * self._limits[0], w * self._limits[1]
        return Command(v, w)

    def _on_tick(self, world: World) -> None:
        people, obstacle = world.touching()
        self._touched[0] |= bool(people)
        self._touched[1] |= obstacle
        if self._view is not None:
            self._view.on_step(world, self._clock.last_sent)

    def _next_frame(self) -> bool:
        """Advance to the next frame; updates what the frame shows. False at the end."""
        world = self.world
        if isinstance(self._clock, FrameClock):
            if not self._clock.next_frame():
                return False
            self._visible = self._visibility.in_view(world.robot.ground_truth()[0], world.people_xy())
            return True
        _, delivery, _, output = next(self._events, (None, None, None, None))
        if delivery is None:
            return False
        frame, capture = delivery
        if self._view is not None:
            self._view.on_frame(delivery, self._clock.last_sent, output)
        self._image, self._seq = frame.image, frame.seq
        self._visible = capture.truth.views[world.target_index].box is not None
        if output is not None:
            self._output = output
            if output.reid is not None:
                self._reid_state = output.reid.state
        return True

    def _next_frame_time(self) -> float:
        """When the next step would end at the latest (s): the next frame's nominal time,
        plus latency and one physics step of rounding when SimRobot delivers it."""
        if isinstance(self._clock, FrameClock):
            return (self._clock.seq + 1) * self._frame_dt - 1e-9
        return (self._seq + 1) * self._frame_dt + self._latency + self.world.model.opt.timestep

    def _observe(self, position, velocity) -> dict:
        """The observation of ``obs_mode``; position, velocity: (2,) the target's true ones in base_link."""
        odom = self.world.robot.odometry()
        if self.obs_mode == "image":
            return image_observation(self._image, odom)
        if self.obs_mode == "pipeline":
            return pipeline_observation(self._output, self._reid_state, self.world.time, odom)
        return state_observation(position, velocity, self._visible, self._noise, self._noise_rng, odom)
