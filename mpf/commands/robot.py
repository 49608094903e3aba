"""``mpf robot``: the MPF pipeline as a ROS 1 node driving a real (or simulated) robot."""
from __future__ import annotations

import argparse


HELP = "follow a person on a ROS 1 robot: camera + odometry in, /cmd_vel out"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", metavar="FILE", default=None,
                        help="robot node YAML (RobotNodeConfig fields; e.g. experiments/configs/robot.yaml)")
    parser.add_argument("--pipeline", metavar="VARIANT", default=None,
                        help="pipeline variant, overriding the config's pipeline: (default WIDTH_GRR)")
    parser.add_argument("--stats", metavar="FILE", default=None,
                        help="write frames processed, ms/frame and latencies as JSON at exit")


def run(args: argparse.Namespace) -> int:
    from mpf.backends.ros.config import load_robot_config
    from mpf.variants import load_pipeline_config

    cfg = load_robot_config(args.config)
    pipeline_cfg = load_pipeline_config(args.pipeline or cfg.pipeline, cfg.pipeline_config)
    from mpf.backends.ros.master import require_master

    require_master("mpf robot")
    from mpf.backends.ros.node import run_node

    return run_node(cfg, pipeline_cfg, args.stats)
