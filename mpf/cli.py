"""The ``mpf`` command: mpf's own subcommands (mpf/commands/) and those installed packages
add through the ``mpf.commands`` entry-point group (the simulator's: sim/commands/). A
command module imports its heavy dependencies only when run, so the robot-side commands
work on a machine without the simulator's dependencies."""
from __future__ import annotations

import argparse
import importlib
import os
import sys
from importlib.metadata import entry_points
from types import ModuleType

# numpy's BLAS on one thread unless the user chose: the pipeline's matrices are small
# (ridge fits of <= 128 x 512), and a thread pool on a loaded machine stalls a 0.5 ms fit
# for 100-200 ms (p99 101 ms against 8.8 ms single-threaded, 2 cores with 2 episodes
# running). Set before anything imports numpy.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from mpf.configio import ConfigError, MissingExtra  # noqa: E402

EXIT_BAD_INPUT = 2
EXTRA_OF = {"mujoco": "sim", "gymnasium": "sim", "trimesh": "sim", "optuna": "tune", "torch": "torch",
            "onnx": "train", "distributed": "cluster", "dask": "cluster", "psycopg": "cluster",
            "foxglove": "view"}
"""The optional extra (pyproject.toml) that installs each top-level module."""

BUILTIN_COMMANDS = ("evaluate", "replay", "robot")
"""mpf's own subcommands, ``mpf/commands/NAME.py`` each."""
ENTRY_POINT_GROUP = "mpf.commands"
"""Entry-point group of further subcommands: NAME = a module like those of mpf/commands/:
``HELP`` (str), ``add_arguments(parser)`` and ``run(args) -> int``, its top level importing
only the standard library and mpf.configio, so building the parser stays cheap."""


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


def command_modules() -> dict[str, ModuleType]:
    """Every subcommand's module by name, in name order: mpf's own and the entry-point group's."""
    modules = {name: importlib.import_module(f"mpf.commands.{name}") for name in BUILTIN_COMMANDS}
    for point in entry_points(group=ENTRY_POINT_GROUP):
        if point.name in modules:
            raise RuntimeError(f"entry point {point.value} of group {ENTRY_POINT_GROUP} names "
                               f"the existing command {point.name!r}")
        modules[point.name] = point.load()
    return dict(sorted(modules.items()))


def build_parser(modules: dict[str, ModuleType] | None = None) -> argparse.ArgumentParser:
    """The full ``mpf`` parser: one subparser per command of ``modules`` (default: command_modules())."""
    parser = argparse.ArgumentParser(prog="mpf", description="Monocular person following testbed")
    sub = parser.add_subparsers(dest="command", required=True)
    for name, module in (command_modules() if modules is None else modules).items():
        module.add_arguments(sub.add_parser(name, help=module.HELP))
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        argv = without_ros_arguments(argv)
    except ConfigError as exc:
        print(f"mpf: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    modules = command_modules()
    args = build_parser(modules).parse_args(argv)
    try:
        return modules[args.command].run(args)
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


if __name__ == "__main__":
    sys.exit(main())
