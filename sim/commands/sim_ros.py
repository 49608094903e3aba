"""``mpf sim-ros``: the simulator as a ROS 1 robot (Dingo + RealSense topics, ground truth)."""
from __future__ import annotations

import argparse
import math

from mpf.configio import ConfigError

HELP = "run a scenario as a ROS 1 robot: camera, odometry, TF, /clock, ground truth; obeys /cmd_vel"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", nargs="?", default="default",
                        help="built-in scenario name (sim/scenes/) or a YAML file (default: default)")
    parser.add_argument("--seed", type=int, default=0, help="seed of every random draw (default 0)")
    pace = parser.add_mutually_exclusive_group()
    pace.add_argument("--rate", type=float, default=1.0, help="sim seconds per wall second (default 1.0)")
    pace.add_argument("--fast", action="store_true", help="run as fast as possible (robot nodes use /clock)")
    parser.add_argument("--seconds", type=float, default=None, help="sim seconds (default: the scenario's)")
    parser.add_argument("--out", default=None,
                        help="folder for metrics.json, timing.json, groundtruth.csv, commands.csv")
    parser.add_argument("--overwrite", action="store_true", help="replace a previous run in --out")
    parser.add_argument("--compressed", action="store_true",
                        help="also publish the image as jpeg sensor_msgs/CompressedImage")
    parser.add_argument("--wait-for-robot", type=float, default=0.0, metavar="S",
                        help="hold sim time at 0 until a node publishes /cmd_vel and subscribes "
                             "to the image, at most S wall seconds (default 0: start at once)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--view", nargs="?", const="8765", default=None, metavar="PORT",
                        help="serve a live Foxglove view on ws://localhost:PORT (default 8765; [view] extra)")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    if not args.fast and not (math.isfinite(args.rate) and args.rate > 0):
        raise ConfigError("--rate", "", f"{args.rate!r} is not allowed; need a positive number")
    from sim.view import view_watcher

    watch = view_watcher(args.view)
    from mpf.backends.ros.master import require_master

    require_master("mpf sim-ros")
    from sim.ros_bridge.bridge import run_sim_ros

    s, timing = run_sim_ros(args.scenario, Path(args.out) if args.out else None, args.seconds, args.seed,
                            None if args.fast else args.rate, args.compressed, args.wait_for_robot,
                            args.overwrite, progress=not args.quiet, watch=watch)
    print(f"mpf_sim: {s['sim_seconds']} sim s in {timing['wall_seconds']} s ({timing['real_time_factor']}x real time), "
          f"{s['frames_published']} frames published, {s['commands_received']} commands received, "
          f"target_correct_ratio {s['target_correct_ratio']}, collisions {s['collisions']}")
    return 0
