"""``mpf robot``: the MPF pipeline as a ROS 1 node driving a real (or simulated) robot."""
from __future__ import annotations

import argparse

from mpf.configio import ConfigError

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
    try:
        import rosgraph
        import rospy  # noqa: F401
    except ImportError:
        raise ConfigError("mpf robot", "", "rospy is not importable: install ROS 1 (Debian: ros-core "
                          "python3-rospy python3-sensor-msgs python3-geometry-msgs python3-nav-msgs "
                          "python3-tf2-msgs) and use a venv made with --system-site-packages") from None
    if not rosgraph.is_master_online():
        raise ConfigError("mpf robot", "ROS_MASTER_URI", f"no ROS master answers at {rosgraph.get_master_uri()}; "
                          "start roscore (or set ROS_MASTER_URI) first")
    from mpf.backends.ros.node import run_node

    return run_node(cfg, pipeline_cfg, args.stats)
