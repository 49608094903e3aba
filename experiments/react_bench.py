"""What reacting people (``react``, sim/humans/crowd.py) cost the kinematic state mode:
``crowd`` (nobody reacts) against ``crowd_react`` (eleven react), same process, one core,
each replaying its own PID-following drive; the runs alternate and the best of the
repeats counts.

    .venv/bin/python experiments/react_bench.py [--seconds 120] [--repeats 3]
"""
from __future__ import annotations

import argparse
import math
import os

import gymnasium as gym

import sim.gym
from experiments.gym_follow import recorded_follow, timed_steps

SCENES = ("crowd", "crowd_react")
"""(react off, react on): the second's speed over the first's is the ratio printed."""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=120.0, help="sim seconds per timed run")
    parser.add_argument("--repeats", type=int, default=3, help="timed runs per scene, alternating")
    args = parser.parse_args()
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    drives = {scene: recorded_follow(scene, 30 * 15 + 30) for scene in SCENES}
    best = {scene: (math.inf, math.inf) for scene in SCENES}  # (wall s, CPU s) per sim s
    for _ in range(args.repeats):
        for scene in SCENES:
            env = gym.make(sim.gym.ENV_ID, scenario=scene, obs_mode="state", physics="kinematic", lost_limit=math.inf)
            _, sim_seconds, wall, cpu, _ = timed_steps(env, drives[scene], args.seconds)
            env.close()
            best[scene] = (min(best[scene][0], wall / sim_seconds), min(best[scene][1], cpu / sim_seconds))
    print(f"kinematic state mode, one core, best of {args.repeats} x {args.seconds:.0f} sim s; real time = sim s / s")
    for scene in SCENES:
        wall, cpu = best[scene]
        print(f"  {scene:<12} {1 / wall:7.1f}x real time (wall)  {1 / cpu:7.1f}x (CPU)")
    (off_wall, off_cpu), (on_wall, on_cpu) = best[SCENES[0]], best[SCENES[1]]
    print(f"  ratio {SCENES[1]} / {SCENES[0]}: {off_wall / on_wall:.2f} (wall)  {off_cpu / on_cpu:.2f} (CPU)")


if __name__ == "__main__":
    main()
