"""A full loop through the Gymnasium env: the PID following controller on the ``state``
observation for one episode, with the return and its reward terms printed.

    .venv/bin/python experiments/gym_follow.py [--scenario default] [--seed 0] [--noise 0.1]
    .venv/bin/python experiments/gym_follow.py --bench   # env steps/s per obs_mode, one core
"""
from __future__ import annotations

import argparse
import os
import time

import gymnasium as gym
import numpy as np

import sim.gym
from mpf.controller.follow import FollowConfig, FollowController, TargetInBase
from sim.gym.observations import StateNoise

BENCH_SECONDS = {"state": 30.0, "image": 6.0, "pipeline": 6.0}
"""Sim seconds stepped per obs_mode in the benchmark."""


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


def bench(scenario: str) -> None:
    """Steps per second of each obs_mode with zero actions after one reset."""
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    import torch
    torch.set_num_threads(1)
    print(f"scenario {scenario}, one core, MUJOCO_GL={os.environ.get('MUJOCO_GL')}")
    for mode, seconds in BENCH_SECONDS.items():
        env = gym.make(sim.gym.ENV_ID, scenario=scenario, obs_mode=mode, duration=seconds + 0.5)
        start = time.perf_counter()
        env.reset(seed=0)
        reset = time.perf_counter() - start
        steps, start = 0, time.perf_counter()
        while True:
            steps += 1
            *_, terminated, truncated, info = env.step(np.zeros(2, np.float32))
            if terminated or truncated or info["time"] >= seconds:
                break
        wall = time.perf_counter() - start
        env.close()
        print(f"  {mode:<8} {steps / wall:8.1f} steps/s  {info['time'] / wall:7.1f}x real time  "
              f"(reset {reset:.2f} s, {steps} steps)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenario", default="default")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--noise", type=float, default=0.0, help="target position noise std (m)")
    parser.add_argument("--dropout", type=float, default=0.0, help="probability of a missing observation")
    parser.add_argument("--bench", action="store_true", help="print env steps/s per obs_mode instead")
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
