"""The base install has no torch and no simulator: the paper's pipeline runs without torch, and
a command whose optional extra is missing names it."""
import json
import os
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

BLOCK = """
import os, sys
BLOCKED = os.environ["BLOCKED_MODULE"]
class Blocked:
    def find_spec(self, name, path=None, target=None):
        if name == BLOCKED or name.startswith(BLOCKED + "."):
            raise ModuleNotFoundError(f"No module named {BLOCKED!r}", name=BLOCKED)
sys.meta_path.insert(0, Blocked())
from mpf.cli import main
code = main(sys.argv[1:])
assert BLOCKED not in sys.modules
raise SystemExit(code)
"""


def mpf_without(module: str, *argv: str, cwd: Path) -> subprocess.CompletedProcess:
    """Run ``mpf ARGV`` in a process where ``module`` cannot be imported."""
    return subprocess.run([sys.executable, "-c", BLOCK, *argv], capture_output=True, text=True, cwd=cwd,
                          env=dict(os.environ, BLOCKED_MODULE=module))


def test_mpf_run_width_grr_runs_with_torch_unimportable(tmp_path):
    out = tmp_path / "run"
    done = mpf_without("torch", "run", "default", "--pipeline", "WIDTH_GRR", "--seconds", "1.5",
                       "--out", str(out), "--quiet", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["frames"] > 15


def test_torch_is_in_no_base_dependency():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert not [d for d in project["dependencies"] if d.lower().startswith("torch")]
    extras = project["optional-dependencies"]
    assert extras["torch"] == ["torch==2.13.0"] and "torch" in extras["train"][0]


def test_a_torch_descriptor_without_torch_is_a_one_line_error(tmp_path):
    config = tmp_path / "mnv2.yaml"
    config.write_text("features: {kind: mobilenetv2}\n")
    done = mpf_without("torch", "run", "default", "--config", str(config), "--seconds", "0.5",
                       "--out", str(tmp_path / "run"), "--quiet", cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip() == ("mpf run: error: this descriptor needs the [torch] extra (torch is not "
                                   "installed): pip install 'mpf-testbed[torch]'")


def test_a_simulator_command_without_mujoco_names_the_sim_extra(tmp_path):
    done = mpf_without("mujoco", "run", "default", "--out", str(tmp_path / "run"), cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip() == ("mpf run: error: mpf run needs the [sim] extra (mujoco is not installed): "
                                   "pip install 'mpf-testbed[sim]'")
    assert not (tmp_path / "run").exists()
