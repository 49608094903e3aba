"""The ``mpf`` command. Simulator commands import sim/ lazily, only when invoked, so
the robot-side commands work on a machine without the simulator's dependencies."""
from __future__ import annotations

import argparse
import importlib
import sys

from mpf.configio import ConfigError, MissingExtra

EXIT_BAD_INPUT = 2
EXTRA_OF = {"mujoco": "sim", "gymnasium": "sim", "trimesh": "sim", "optuna": "tune", "torch": "torch",
            "onnx": "train", "distributed": "cluster", "dask": "cluster", "psycopg": "cluster"}
"""The optional extra (pyproject.toml) that installs each top-level module."""


def _add_run(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run a headless closed-loop episode in the simulator")
    p.add_argument("scenario", nargs="?", default="default",
                   help="built-in scenario name (sim/scenes/) or a YAML file (default: default)")
    p.add_argument("--controller", choices=["oracle"], default=None,
                   help="oracle: follow the ground-truth target position (perception-free upper bound; "
                        "the default without --pipeline)")
    p.add_argument("--pipeline", metavar="VARIANT", default=None,
                   help="run the MPF pipeline: WIDTH_GRR (the paper's, = GRR_SLT_64), GRR_ST_<N>, "
                        "GRR_SLT_<N>, WIDTH_CCF, HEIGHT_CCF, CCF_<N>")
    p.add_argument("--config", metavar="FILE", default=None,
                   help="pipeline YAML config (any PipelineConfig field; optional top-level variant:)")
    p.add_argument("--out", required=True, help="output folder (created; must not hold a previous run)")
    p.add_argument("--seconds", type=float, default=None, help="sim seconds to run (default: the scenario's duration)")
    p.add_argument("--seed", type=int, default=0, help="seed of every random draw (default 0)")
    p.add_argument("--video", action="store_true", help="also write video.mp4")
    p.add_argument("--overwrite", action="store_true", help="replace a previous run in --out")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def _add_bench(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="print performance figures")
    p.add_argument("what", choices=["sim", "pipeline"],
                   help="sim: physics, rendering and real-time factor; pipeline: ms/frame per stage on one core")
    p.add_argument("--scenario", default="default")
    p.add_argument("--variant", default="WIDTH_GRR", help="pipeline variant for `bench pipeline`")
    p.add_argument("--config", metavar="FILE", default=None,
                   help="pipeline YAML config for `bench pipeline` (as for mpf run --config)")
    p.add_argument("--seconds", type=float, default=20.0, help="sim seconds of each episode")


def _add_tune(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("tune", help="tune controller (or any pipeline) parameters with a persistent Optuna study")
    p.add_argument("--study", required=True, help="study name; its files go to STORAGE/NAME/ (a rerun resumes it)")
    p.add_argument("--scenarios", required=True, help="comma-separated scenario names or YAML files")
    p.add_argument("--trials", type=int, required=True, help="completed trials the study should hold")
    p.add_argument("--jobs", type=int, default=1, help="worker processes sharing the study (default 1)")
    p.add_argument("--mode", choices=["state", "full"], default="state",
                   help="state: PID on noisy ground truth, no rendering (fast); full: the real pipeline (slow)")
    p.add_argument("--params", metavar="FILE", default=None,
                   help="parameter-range YAML (default experiments/configs/tune_controller.yaml)")
    p.add_argument("--config", metavar="FILE", default=None,
                   help="base pipeline YAML (as for mpf run --config); its values are the defaults")
    p.add_argument("--seeds", type=int, default=3, help="tuning episodes per scenario, seeds 0..K-1 (default 3)")
    p.add_argument("--holdout-seeds", type=int, default=3,
                   help="held-out episodes per scenario, seeds 1000..1000+K-1 (default 3)")
    p.add_argument("--seconds", type=float, default=None, help="sim seconds per episode (default: the scenario's)")
    p.add_argument("--storage", default="runs/tune",
                   help="folder of the studies (default runs/tune), or a shared database postgresql://USER@HOST:PORT/DB "
                        "([cluster] extra; the study's files then go to runs/tune/NAME/)")
    p.add_argument("--seed", type=int, default=0, help="sampler seed (default 0)")
    p.add_argument("--plot", action="store_true", help="also write the optimisation history as history.png")


def _add_regress(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("regress", help="run a scenario suite in parallel and compare it with the "
                       "committed baseline (exit 1 on any regression)")
    p.add_argument("--suite", default="default", help="suite name in the suites file (default: default)")
    p.add_argument("--seeds", type=int, default=None, help="run seeds 0..K-1 of every entry instead of its list")
    p.add_argument("--jobs", type=int, default=2, help="worker processes (default 2); 1 runs the episodes in this process")
    p.add_argument("--engine", default="local",
                   help="local: --jobs processes here (default); dask: one Dask task per episode ([cluster] extra)")
    p.add_argument("--address", default=None,
                   help="Dask scheduler tcp://HOST:PORT for --engine dask (default: a local cluster of --jobs workers)")
    p.add_argument("--out", default="runs/regress",
                   help="folder of report.md, report.json and the episodes' runs (default runs/regress)")
    p.add_argument("--baseline", default=None, help="thresholds file (default experiments/regression/baseline.yaml)")
    p.add_argument("--suites-file", default=None, help="suite definitions (default experiments/regression/suites.yaml)")
    p.add_argument("--update-baseline", action="store_true",
                   help="rewrite the suite's baseline entries from this run (margins kept), for a reviewed change")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


COMMAND_MODULES = ("record", "evaluate", "replay", "robot", "sim-ros", "train-descriptor")
"""Modules of the further subcommands, ``mpf/commands/NAME.py`` each: ``HELP`` (str),
``add_arguments(parser)`` and ``run(args) -> int``; their top level imports only the
standard library and mpf.configio, so building the parser stays cheap."""


ROS_NODE_COMMANDS = ("robot", "sim-ros")
"""Commands roslaunch starts as nodes: it appends ``__name:=``, ``__log:=`` and remappings."""


def without_ros_arguments(argv: list[str]) -> list[str]:
    """``argv`` without roslaunch's ``NAME:=VALUE`` arguments (``rospy.myargv``) when it
    runs a ROS node command; rospy reads them from sys.argv itself."""
    if not argv or argv[0] not in ROS_NODE_COMMANDS or not any(":=" in a for a in argv):
        return argv
    try:
        from rospy import myargv
    except ImportError:
        raise ConfigError(f"mpf {argv[0]}", "", "ROS arguments (NAME:=VALUE) given but rospy is not importable; "
                          "install python3-rospy") from None
    return myargv(argv)


def _command_module(name: str):
    return importlib.import_module(f"mpf.commands.{name.replace('-', '_')}")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="mpf", description="Monocular person following testbed")
    sub = parser.add_subparsers(dest="command", required=True)
    _add_run(sub)
    _add_bench(sub)
    _add_tune(sub)
    _add_regress(sub)
    for name in COMMAND_MODULES:
        module = _command_module(name)
        module.add_arguments(sub.add_parser(name, help=module.HELP))
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        argv = without_ros_arguments(argv)
    except ConfigError as exc:
        print(f"mpf: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    args = build_parser().parse_args(argv)
    try:
        if args.command == "run":
            if args.controller == "oracle" and (args.pipeline or args.config):
                raise ConfigError("mpf run", "", "--controller oracle and --pipeline/--config exclude each other")
            from sim.episode import run_command
            return run_command(args)
        if args.command == "bench":
            from sim.bench import bench_command
            return bench_command(args)
        if args.command == "regress":
            from sim.regress import regress_command
            return regress_command(args)
        if args.command == "tune":
            from sim.tune.report import tune_command
            return tune_command(args)
        if args.command in COMMAND_MODULES:
            return _command_module(args.command).run(args)
    except ModuleNotFoundError as exc:
        module = (exc.name or "").split(".")[0]
        if module not in EXTRA_OF:
            raise
        missing = MissingExtra(f"mpf {args.command}", EXTRA_OF[module], module)
        print(f"mpf {args.command}: error: {missing}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (ConfigError, MissingExtra) as exc:
        print(f"mpf {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 1


if __name__ == "__main__":
    sys.exit(main())
