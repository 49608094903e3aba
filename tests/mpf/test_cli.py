"""The ``mpf`` command: mpf's own subcommands plus the ``mpf.commands`` entry-point group
(the simulator's), a parser that needs no simulator, and the robot commands on an install
where the simulator cannot be imported."""
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from mpf.cli import BUILTIN_COMMANDS, ENTRY_POINT_GROUP, build_parser, command_modules

ROOT = Path(__file__).resolve().parents[2]
DECLARED = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["entry-points"][ENTRY_POINT_GROUP]

BLOCKED_MAIN = """
import os, sys
BLOCKED = os.environ["BLOCKED_MODULES"].split(",")
class Blocked:
    def find_spec(self, name, path=None, target=None):
        top = name.split(".")[0]
        if top in BLOCKED:
            raise ModuleNotFoundError(f"No module named {top!r}", name=top)
sys.meta_path.insert(0, Blocked())
from mpf.cli import main
try:
    code = main(sys.argv[1:])
except SystemExit as exc:  # --help
    code = exc.code
loaded = [m for m in sys.modules if m.split(".")[0] in BLOCKED]
if os.environ.get("PARSER_ONLY"):  # building the parser imports no more of sim/ than its commands
    loaded += [m for m in sys.modules if m.startswith("sim.") and not m.startswith("sim.commands")]
assert not loaded, sorted(loaded)
raise SystemExit(code)
"""


def mpf_without(modules: tuple[str, ...], *argv: str, parser_only: bool = False) -> subprocess.CompletedProcess:
    """``mpf ARGV`` in a process where ``modules`` cannot be imported; it fails if they (with
    ``parser_only``: or any of sim/ beyond sim/commands/) were imported."""
    env = dict(os.environ, BLOCKED_MODULES=",".join(modules), PARSER_ONLY="1" if parser_only else "")
    return subprocess.run([sys.executable, "-c", BLOCKED_MAIN, *argv], capture_output=True, text=True, env=env)


def test_every_declared_command_is_installed_and_listed_by_mpf_help():
    modules = command_modules()
    assert set(modules) == set(BUILTIN_COMMANDS) | set(DECLARED), (
        "the installed entry points differ from pyproject.toml: refresh the install "
        "(pip install -c constraints.txt --no-deps -e .)")
    assert {name: modules[name].__name__ for name in DECLARED} == DECLARED
    help_text = build_parser().format_help()
    for name, module in modules.items():
        assert f"    {name} " in help_text and module.HELP.split()[0] in help_text


def test_the_parser_and_the_robot_commands_need_no_simulator_tuner_or_torch():
    heavy = ("mujoco", "gymnasium", "trimesh", "optuna", "torch")
    done = mpf_without(heavy, "--help", parser_only=True)
    assert done.returncode == 0, done.stderr
    for name in set(BUILTIN_COMMANDS) | set(DECLARED):
        assert f"    {name} " in done.stdout
    for command in ("robot", "evaluate", "replay", "run", "regress"):
        done = mpf_without(heavy, command, "--help", parser_only=True)
        assert done.returncode == 0 and done.stdout.startswith(f"usage: mpf {command}"), done.stderr


def test_a_missing_simulator_still_runs_a_robot_command_and_names_the_extra_for_a_sim_one(tmp_path):
    bag = tmp_path / "missing.bag"
    done = mpf_without(("mujoco",), "evaluate", str(bag), "--pipeline", "WIDTH_GRR", "--quiet")
    assert done.returncode == 2 and done.stderr.startswith(f"mpf evaluate: error: {bag}"), done.stderr
    assert "[sim]" not in done.stderr
    done = mpf_without(("mujoco",), "regress", "--suite", "smoke", "--out", str(tmp_path / "o"))
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip() == ("mpf regress: error: mpf regress needs the [sim] extra (mujoco is not installed): "
                                   "pip install 'mpf-testbed[sim]'")


@pytest.mark.parametrize("preset, expected", [(None, "1"), ("4", "4")])
def test_the_command_keeps_numpys_blas_on_one_thread_unless_the_user_chose(preset, expected):
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    if preset is not None:
        env["OPENBLAS_NUM_THREADS"] = preset
    code = "import mpf.cli, os, numpy; print(os.environ['OPENBLAS_NUM_THREADS'])"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == expected
