"""The tuning objective: the cost of one following episode, and episodes to score.

Cost of an episode (lower is better), over the time after the scenario's
``follow.start_after`` (before it the robot is held), with d the true horizontal
distance base_link -> target axis (m), D the scenario's ``follow.distance`` (m), time
shares weighted by each step's duration::

    J = distance_error * mean|d - D|                          [1/m * m]
      + outside_band   * share of time with |d - D| > band    (band 0.5 m: around
                                                               D = 1.5 m this is 1-2 m)
      + lost           * share of time the target is lost
      + wrong_person   * share of time the pipeline follows someone else (full mode)
      + smoothness     * (mean |dv/dt| + mean |dw/dt|) of the commands sent
      + collision      * contact onsets with people, walls or furniture

"Lost" is: not in view by 2-D geometry (``state`` mode: field of view, range and
occlusion, sim.kinematic.visibility) or the pipeline's target_lost_seconds (``full``
mode). A trial's value is the mean J over its (scenario, seed) episodes.

``state`` mode drives the robot node's follow loop (mpf.follow_loop.FollowLoop: the
pipeline's controller and caps for other people, mpf.controller.steering, within the
robot's limits and through its SafetyGuard) with a follower of the env's noisy
ground-truth target (sim.followers.StateFollower; PersonFollowingEnv, obs_mode "state":
no rendering, no latency), ticked once per frame (15 Hz, not the node's 20 Hz: the
state env steps frame by frame), in the kinematic world (sim.kinematic, no MuJoCo
stepping) or, with physics "mujoco", the MuJoCo world;
``full`` mode runs the real pipeline through sim.episode.run_episode and reads its
groundtruth.csv.
"""
from __future__ import annotations

import csv
import dataclasses
import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from mpf.backends.ros.config import RobotNodeConfig
from mpf.follow_loop import FollowLoop
from mpf.pipeline import PipelineConfig
from sim.followers import StateFollower
from sim.gym.observations import StateNoise

COMPONENTS = ("distance_error_m", "outside_band_share", "lost_share", "wrong_person_share",
              "smoothness", "contacts")


@dataclass(frozen=True)
class ObjectiveWeights:
    """Weights of the episode cost J (see sim.tune.objective)."""

    distance_error: float = field(default=1.0, metadata=dict(
        doc="weight of the mean |d - follow.distance|", unit="1/m", range=(0.0, None)))
    outside_band: float = field(default=1.0, metadata=dict(
        doc="weight of the share of time with |d - follow.distance| > band", range=(0.0, None)))
    band: float = field(default=0.5, metadata=dict(
        doc="half-width of the distance band around follow.distance", unit="m", range=(0.01, 5.0)))
    lost: float = field(default=1.0, metadata=dict(
        doc="weight of the share of time the target is lost", range=(0.0, None)))
    wrong_person: float = field(default=1.0, metadata=dict(
        doc="weight of the share of time a wrong person is followed (full mode)", range=(0.0, None)))
    smoothness: float = field(default=0.1, metadata=dict(
        doc="weight of mean |dv/dt| + mean |dw/dt| of the commands", unit="1/(m/s^2)", range=(0.0, None)))
    collision: float = field(default=100.0, metadata=dict(
        doc="penalty per contact onset with a person, wall or furniture", range=(0.0, None)))


@dataclass(frozen=True)
class EpisodeTrace:
    """Per-step ground truth of the scored part of an episode, arrays of shape (n,).

    dt (s) step durations, distance (m) to the target, v (m/s) and w (rad/s) the
    commands sent at each step; lost_s / wrong_s (s) and contacts (count) in total.
    """

    follow_distance: float
    dt: np.ndarray
    distance: np.ndarray
    v: np.ndarray
    w: np.ndarray
    lost_s: float
    wrong_s: float
    contacts: int


def components(trace: EpisodeTrace, weights: ObjectiveWeights) -> dict[str, float]:
    """The unweighted cost components (names in COMPONENTS) of one episode."""
    dt = trace.dt
    total = float(dt.sum())
    if total <= 0.0:
        raise ValueError("episode has no scored time: is it shorter than follow.start_after?")
    error = np.abs(trace.distance - trace.follow_distance)
    rates = [np.abs(np.diff(c)) / np.maximum(dt[1:], 1e-9) for c in (trace.v, trace.w)]
    smooth = sum(float(np.average(r, weights=dt[1:])) if len(r) else 0.0 for r in rates)
    return {"distance_error_m": float(np.average(error, weights=dt)),
            "outside_band_share": float(dt[error > weights.band].sum() / total),
            "lost_share": min(trace.lost_s / total, 1.0),
            "wrong_person_share": min(trace.wrong_s / total, 1.0),
            "smoothness": smooth,
            "contacts": float(trace.contacts)}


def cost(parts: dict[str, float], weights: ObjectiveWeights) -> float:
    """J of one episode from its components."""
    w = weights
    return (w.distance_error * parts["distance_error_m"] + w.outside_band * parts["outside_band_share"]
            + w.lost * parts["lost_share"] + w.wrong_person * parts["wrong_person_share"]
            + w.smoothness * parts["smoothness"] + w.collision * parts["contacts"])


def state_traces(scenario: str, seeds: list[int], config: PipelineConfig, noise: StateNoise,
                 seconds: float | None, physics: str = "kinematic",
                 robot: RobotNodeConfig = RobotNodeConfig()) -> list[EpisodeTrace]:
    """Episodes of the follow loop of ``robot`` with config.controller on the noisy
    ground truth, in the ``physics`` world ("kinematic" or "mujoco")."""
    from sim.gym.env import PersonFollowingEnv

    env = PersonFollowingEnv(scenario, obs_mode="state", lost_limit=math.inf, duration=seconds, noise=noise,
                             physics=physics)
    try:
        return [_state_episode(env, seed, config, robot) for seed in seeds]
    finally:
        env.close()


def _state_episode(env, seed: int, config: PipelineConfig, robot: RobotNodeConfig) -> EpisodeTrace:
    obs, info = env.reset(seed=seed)
    world = env.world
    follow = world.scenario.follow
    follower = StateFollower(world, dataclasses.replace(config.controller, distance=follow.distance), robot.safety)
    loop = FollowLoop(follower, robot.safety)
    rows, lost, contacts, touching = [], 0.0, 0, False
    while True:
        now = info["time"]
        if loop.paused != (now < follow.start_after):
            loop.on_pause(not loop.paused)
        loop.on_odometry(world.robot.odometry(), now)
        follower.observe(obs, now)
        loop.on_frame(None, [], now)
        command, _ = loop.tick(now)
        obs, _, terminated, truncated, info = env.step(np.array([command.v, command.w], np.float32))
        if not info["holding"]:
            dt = info["time"] - (rows[-1][0] if rows else follow.start_after)
            rows.append((info["time"], dt, info["distance"], command.v, command.w))
            lost += 0.0 if info["target_in_view"] else dt
            touched = info["touched_person"] or info["touched_obstacle"]
            contacts += int(touched and not touching)
            touching = touched
        if terminated or truncated:
            break
    _, dt, distance, v, w = (np.array(c, float) for c in zip(*rows)) if rows else [np.zeros(0)] * 5
    return EpisodeTrace(follow.distance, dt, distance, v, w, lost, 0.0, contacts)


def full_traces(scenario: str, seeds: list[int], config: PipelineConfig,
                seconds: float | None) -> list[EpisodeTrace]:
    """Episodes of the real pipeline ``config`` (rendering, detector oracle, Re-ID)."""
    from sim.episode import run_episode
    from sim.scenario import load_scenario

    follow = load_scenario(scenario)[0].follow
    traces = []
    with tempfile.TemporaryDirectory(prefix="mpf-tune-") as tmp:
        for seed in seeds:
            out = Path(tmp) / f"seed{seed}"
            summary = run_episode(scenario, out, seconds, seed, progress=False, pipeline=config).metrics
            traces.append(_read_groundtruth(out / "groundtruth.csv", follow, summary))
    return traces


def _read_groundtruth(path: Path, follow, summary: dict) -> EpisodeTrace:
    with open(path, newline="", encoding="utf-8") as f:
        rows = [r for r in csv.DictReader(f) if float(r["t"]) >= follow.start_after]
    t = np.array([float(r["t"]) for r in rows])
    dt = np.diff(t, prepend=follow.start_after)
    distance = np.array([math.hypot(float(r[f"{follow.target}.x"]) - float(r["robot_x"]),
                                    float(r[f"{follow.target}.y"]) - float(r["robot_y"])) for r in rows])
    v = np.array([float(r["cmd_v"]) for r in rows])
    w = np.array([float(r["cmd_w"]) for r in rows])
    return EpisodeTrace(follow.distance, dt, distance, v, w, float(summary.get("target_lost_seconds") or 0.0),
                        float(summary.get("wrong_person_seconds") or 0.0),
                        int(summary["collisions"]) + int(summary["obstacle_contacts"]))
