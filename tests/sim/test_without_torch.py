"""The default install has no torch: the paper's pipeline must run without it."""
import json
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

BLOCK_TORCH = """
import sys
class NoTorch:
    def find_spec(self, name, path=None, target=None):
        if name == "torch" or name.startswith("torch."):
            raise ImportError("torch is blocked in this test")
sys.meta_path.insert(0, NoTorch())
from mpf.cli import main
code = main(sys.argv[1:])
assert "torch" not in sys.modules
raise SystemExit(code)
"""


def test_mpf_run_width_grr_runs_with_torch_unimportable(tmp_path):
    out = tmp_path / "run"
    subprocess.run([sys.executable, "-c", BLOCK_TORCH, "run", "default", "--pipeline", "WIDTH_GRR",
                    "--seconds", "1.5", "--out", str(out), "--quiet"], check=True, cwd=tmp_path)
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
    done = subprocess.run([sys.executable, "-c", BLOCK_TORCH, "run", "default", "--config", str(config),
                           "--seconds", "0.5", "--out", str(tmp_path / "run"), "--quiet"],
                          capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip() == ("mpf run: error: this descriptor needs the [torch] extra (torch is not "
                                   "installed): pip install 'mpf-testbed[torch]'")
