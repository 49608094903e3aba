"""``mpf robot``: the MPF pipeline as a ROS 1 node driving a real (or simulated) robot.

Started by hand or by roslaunch (``launch/mpf_robot.launch``): roslaunch's own
arguments (``__name:=``, ``__log:=``, remappings) are taken out before parsing (see
``mpf.cli``) and reach ``rospy.init_node`` through sys.argv. The node's config is the
``--config`` file, then the fields of the ``~config`` parameter, then ``--pipeline``.
"""
from __future__ import annotations

import argparse


HELP = "follow a person on a ROS 1 robot: camera + odometry in, cmd_vel out"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", metavar="FILE", default=None,
                        help="robot node YAML (RobotNodeConfig fields; e.g. experiments/configs/robot.yaml); "
                             "the ~config parameter's fields override it")
    parser.add_argument("--pipeline", metavar="VARIANT", default=None,
                        help="pipeline variant, overriding the config's pipeline: (default WIDTH_GRR)")
    parser.add_argument("--stats", metavar="FILE", default=None,
                        help="write frames processed, ms/frame and latencies as JSON at exit")


def run(args: argparse.Namespace) -> int:
    from mpf.backends.ros.config import load_robot_config, with_overrides
    from mpf.variants import load_pipeline_config

    def pipeline_of(cfg):
        return load_pipeline_config(args.pipeline or cfg.pipeline, cfg.pipeline_config)

    cfg = load_robot_config(args.config)
    pipeline_cfg = pipeline_of(cfg)  # a bad file fails before ROS is asked
    from mpf.backends.ros.master import require_master

    require_master("mpf robot")
    from mpf.backends.ros.node import config_param, run_node, start_node

    stop = start_node()
    params, source = config_param()
    if params is not None:
        cfg = with_overrides(cfg, params, source)
        pipeline_cfg = pipeline_of(cfg)
    return run_node(cfg, pipeline_cfg, stop, args.stats)
