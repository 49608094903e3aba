"""`mpf record SCENARIO --out FILE.bag|DIR [--format ros1|ros2|mcap]`: an oracle-driven sim
episode as a ROS 1 bag, or a ROS 2 bag folder (sqlite3 or MCAP storage)."""
from __future__ import annotations

import argparse

HELP = "record a simulated episode (oracle follower) as a ROS 1 or ROS 2 bag with ground truth and detections"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scenario", help="built-in scenario name (sim/scenes/) or a YAML file")
    parser.add_argument("--out", required=True, metavar="FILE.bag|DIR",
                        help="bag to write (must not exist): a file for ros1, a folder for ros2 and mcap")
    parser.add_argument("--format", default="ros1", metavar="ros1|ros2|mcap",
                        help="ros1: ROS 1 bag (default); ros2: rosbag2 folder, sqlite3 storage; "
                             "mcap: rosbag2 folder, MCAP storage (opens in Foxglove)")
    parser.add_argument("--seed", type=int, default=0, help="seed of every random draw (default 0)")
    parser.add_argument("--seconds", type=float, default=None,
                        help="sim seconds to record (default: the scenario's duration)")
    parser.add_argument("--jpeg-quality", type=int, default=90, help="JPEG quality 1-100 (default 90)")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing bag")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from sim.record import record_episode

    s = record_episode(args.scenario, Path(args.out), args.seconds, args.seed, args.jpeg_quality,
                       args.overwrite, progress=not args.quiet, bag_format=args.format)
    print(f"wrote {s['bag']} ({s['format']}): {s['frames']} frames, {s['sim_seconds']:.2f} s of sim time, "
          f"{s['bytes'] / 1e6:.1f} MB, recorded in {s['wall_seconds']:.1f} s "
          f"({s['real_time_factor']}x real time)")
    return 0
