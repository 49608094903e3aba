"""The simulator's commands from a folder outside the checkout: the scenes, suites, baseline,
faults and tuning ranges they default to are package data, not paths relative to the
working directory (the built wheel is checked the same way by .ci/run)."""
import json
import os
import subprocess
import sys
from pathlib import Path

MPF = Path(sys.executable).with_name("mpf")


def mpf(*argv: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(MPF), *argv], cwd=cwd, capture_output=True, text=True,
                          env=dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl")))


def test_mpf_run_default_from_another_folder(tmp_path):
    done = mpf("run", "default", "--seconds", "0.5", "--out", "run", "--quiet", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert json.loads((tmp_path / "run" / "metrics.json").read_text())["frames"] > 0


def test_mpf_regress_finds_the_packaged_suites_from_another_folder(tmp_path):
    done = mpf("regress", "--help", cwd=tmp_path)
    assert done.returncode == 0 and done.stdout.startswith("usage: mpf regress"), done.stderr
    done = mpf("regress", "--suite", "nope", "--out", "o", cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    error = done.stderr.strip()
    assert error.startswith("mpf regress: error: ") and "sim/regress/data/suites.yaml: suites: no suite 'nope'" in error
    assert {"default", "smoke", "faults_ci"} <= set(error.split("; suites: ")[1].split(", "))
    assert not (tmp_path / "o").exists()
