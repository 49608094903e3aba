"""A full loop through the Gymnasium env: the PID following controller on the ``state``
observation for one episode, with the return and its reward terms printed.

    .venv/bin/python experiments/gym_follow.py [--scenario default] [--seed 0] [--noise 0.1]
    .venv/bin/python experiments/gym_follow.py --bench   # env steps/s per obs_mode and physics
"""
from __future__ import annotations

import argparse
import math
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")  # the image and pipeline runs of --bench render headless

import gymnasium as gym
import numpy as np

import sim.gym
from mpf.controller.follow import FollowConfig, FollowController, TargetInBase
from sim.gym.observations import StateNoise

BENCH_RUNS = (("state", "kinematic", 60.0, True), ("state", "kinematic", 60.0, False),
              ("state", "mujoco", 10.0, True), ("image", "mujoco", 6.0, True), ("pipeline", "mujoco", 6.0, True))
"""(obs_mode, physics, sim seconds stepped, through gymnasium.make's wrappers (else env.unwrapped))
of the benchmark."""


def follow_episode(scenario: str, seed: int, noise: StateNoise) -> tuple[float, dict[str, float], dict]:
    """Return, summed reward terms and the last info of one PID-driven episode."""
    env = gym.make(sim.gym.ENV_ID, scenario=scenario, obs_mode="state", noise=noise)
    obs, info = env.reset(seed=seed)
    controller = FollowController(FollowConfig(distance=env.unwrapped.world.scenario.follow.distance))
    total, terms = 0.0, {}
    while True:
        target = None
        if obs["has_target"]:
            target = TargetInBase(info["time"], obs["target"][:2].astype(float), obs["target"][2:].astype(float))
        command = controller.step(info["time"], target)
        obs, reward, terminated, truncated, info = env.step(np.array([command.v, command.w], np.float32))
        total += reward
        for name, value in info["reward_terms"].items():
            terms[name] = terms.get(name, 0.0) + value
        if terminated or truncated:
            env.close()
            return total, terms, info


def recorded_follow(scenario: str, steps: int) -> list[np.ndarray]:
    """The PID follower's actions over ``steps`` steps of a kinematic state episode
    (seed 0), recorded before timing so that replaying them costs the env alone."""
    env = gym.make(sim.gym.ENV_ID, scenario=scenario, obs_mode="state", physics="kinematic",
                   lost_limit=math.inf)
    obs, info = env.reset(seed=0)
    controller = FollowController(FollowConfig(distance=env.unwrapped.world.scenario.follow.distance))
    actions = []
    while len(actions) < steps:
        target = None
        if obs["has_target"]:
            target = TargetInBase(info["time"], obs["target"][:2].astype(float), obs["target"][2:].astype(float))
        command = controller.step(info["time"], target)
        actions.append(np.array([command.v, command.w], np.float32))
        obs, _, terminated, truncated, info = env.step(actions[-1])
        if terminated or truncated:
            obs, info = env.reset(seed=0)
    env.close()
    return actions


def timed_steps(env, actions: list[np.ndarray], seconds: float) -> tuple[int, float, float, float, float]:
    """Step ``env`` replaying ``actions`` for ``seconds`` sim seconds (a new episode after a
    collision): (steps, sim s, wall s, CPU s, wall s of the first reset)."""
    start = time.perf_counter()
    env.reset(seed=0)
    reset = time.perf_counter() - start
    steps, sim_seconds, t0 = 0, 0.0, 0.0
    wall, cpu = time.perf_counter(), time.process_time()
    while sim_seconds < seconds:
        *_, terminated, truncated, info = env.step(actions[steps % len(actions)])
        steps += 1
        if terminated or truncated:  # a collision or the episode's end: go on from a new episode
            sim_seconds += info["time"] - t0
            _, info = env.reset(seed=steps)
            t0 = info["time"]
        elif info["time"] - t0 + sim_seconds >= seconds:
            sim_seconds += info["time"] - t0
    return steps, sim_seconds, time.perf_counter() - wall, time.process_time() - cpu, reset


def bench(scenario: str) -> None:
    """Env steps per second (wall and CPU time) of each (obs_mode, physics), one core."""
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    print(f"scenario {scenario}, one core, replaying a PID-following drive; real time = sim s / s")
    actions = recorded_follow(scenario, int(max(r[2] for r in BENCH_RUNS) * 15) + 30)
    for mode, physics, seconds, wrapped in BENCH_RUNS:
        env = gym.make(sim.gym.ENV_ID, scenario=scenario, obs_mode=mode, physics=physics,
                       duration=seconds + 0.5, lost_limit=math.inf)
        env = env if wrapped else env.unwrapped
        steps, sim_seconds, wall, cpu, reset = timed_steps(env, actions, seconds)
        env.close()
        print(f"  {mode:<8} {physics:<9} {'' if wrapped else 'unwrapped':<9} {steps / wall:8.0f} steps/s "
              f"{sim_seconds / wall:7.1f}x real time (wall)  {steps / cpu:8.0f} steps/s {sim_seconds / cpu:7.1f}x (CPU)"
              f"  reset {reset:.2f} s, {steps} steps")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenario", default="default")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--noise", type=float, default=0.0, help="target position noise std (m)")
    parser.add_argument("--dropout", type=float, default=0.0, help="probability of a missing observation")
    parser.add_argument("--bench", action="store_true", help="print env steps/s per obs_mode and physics instead")
    args = parser.parse_args()
    if args.bench:
        bench(args.scenario)
        return
    start = time.perf_counter()
    total, terms, info = follow_episode(args.scenario, args.seed, StateNoise(args.noise, dropout=args.dropout))
    print(f"{args.scenario} seed {args.seed}: return {total:.3f} over {info['time']:.1f} sim s "
          f"in {time.perf_counter() - start:.1f} s wall")
    print("  " + ", ".join(f"{name} {value:.3f}" for name, value in terms.items()))


if __name__ == "__main__":
    main()
