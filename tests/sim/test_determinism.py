"""Determinism: one scenario, seed and configuration give bit-identical logs and metrics
in two runs, for the oracle controller and every pipeline variant.

Both runs go through ``mpf run`` in this process, one after the other, so state leaking
from one episode into the next (module globals, RNGs, caches) would show up too; one more
run in a fresh process with another string-hash seed catches set/dict-order and
per-process state (thread counts) differences. Nothing
is left out of the comparison: the wall-clock figures live in timing.csv and
timing.json, which are checked for their columns and keys only.
"""
import csv
import io
import json
import os
import subprocess
import sys
from contextlib import redirect_stdout
from pathlib import Path

import pytest

from mpf.cli import main
from mpf.pipeline import STAGES

REPO = Path(__file__).resolve().parents[2]

KINDS = [("oracle", 2.0), ("WIDTH_GRR", 1.5), ("GRR_ST_16", 1.5), ("GRR_SLT_16", 1.5),
         ("WIDTH_CCF", 1.5), ("CCF_16", 1.5), ("HEIGHT_CCF", 2.0)]
"""(controller or pipeline variant, sim seconds): long enough for every Re-ID to leave
its initial state (HEIGHT_CCF picks its target at 1.8 s); a small N fills the sample
sets early."""
DETERMINISTIC = ("groundtruth.csv", "metrics.json")
"""Files of every run compared byte for byte; pipeline runs add frames.csv."""
TIMING_KEYS = {"wall_seconds", "real_time_factor", "sim_ms_per_frame"}
"""timing.json of every run; pipeline runs add ms_per_frame."""


def run_args(out, kind: str, seconds: float) -> list[str]:
    args = ["run", "default", "--out", str(out), "--seconds", str(seconds), "--seed", "5", "--quiet"]
    return args + (["--controller", "oracle"] if kind == "oracle" else ["--pipeline", kind])


def run(out, kind: str, seconds: float) -> None:
    with redirect_stdout(io.StringIO()):
        assert main(run_args(out, kind, seconds)) == 0


def read_csv(path) -> list[list[str]]:
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.reader(f))


@pytest.fixture(scope="module")
def first_run(tmp_path_factory):
    """The folder of the first in-process run of a kind, made once per test process: the
    WIDTH_GRR one is compared with a second run here and with the run in another process."""
    folders = {}

    def get(kind: str, seconds: float) -> Path:
        if (kind, seconds) not in folders:
            folders[kind, seconds] = tmp_path_factory.mktemp(kind) / "first"
            run(folders[kind, seconds], kind, seconds)
        return folders[kind, seconds]
    return get


@pytest.mark.parametrize("kind, seconds", KINDS, ids=[k for k, _ in KINDS])
def test_two_runs_give_identical_logs_and_metrics(tmp_path, first_run, kind, seconds):
    first, second = first_run(kind, seconds), tmp_path / "b"
    run(second, kind, seconds)
    pipeline = kind != "oracle"
    names = DETERMINISTIC + (("frames.csv",) if pipeline else ())
    for name in names:
        assert (first / name).read_bytes() == (second / name).read_bytes(), f"{name} differs between runs"
    expected = set(names) | {"timing.json", "plot.png"} | ({"timing.csv"} if pipeline else set())
    assert {p.name for p in first.iterdir()} == expected

    metrics = json.loads((first / "metrics.json").read_text())
    assert not any("wall" in key or "ms_per_frame" in key or "real_time" in key for key in metrics)
    timing = json.loads((first / "timing.json").read_text())
    assert set(timing) == TIMING_KEYS | ({"ms_per_frame"} if pipeline else set())
    assert timing["wall_seconds"] > 0 and timing["real_time_factor"] > 0
    if not pipeline:
        return
    assert set(timing["ms_per_frame"]) == set(STAGES)

    frames = read_csv(first / "frames.csv")
    assert len(frames) > 20 and not any(c.startswith("ms_") for c in frames[0])
    states = {row[frames[0].index("state")] for row in frames[1:]}
    assert states - {"INITIAL"}, f"the Re-ID never left its initial state: {states}"  # it did run
    timing_rows = read_csv(first / "timing.csv")
    assert timing_rows[0] == ["t"] + [f"ms_{s}" for s in STAGES]
    assert [r[0] for r in timing_rows[1:]] == [r[0] for r in frames[1:]]  # one row per frame, same stamps
    detect = [r[1] for r in timing_rows[1:]]
    assert all(float(ms) >= 0 for ms in detect if ms) and any(detect)


def test_a_run_in_another_process_gives_the_same_bytes(tmp_path, first_run):
    here, there = first_run("WIDTH_GRR", 1.5), tmp_path / "there"
    env = dict(os.environ, PYTHONHASHSEED="12345", MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    subprocess.run([sys.executable, "-m", "mpf", *run_args(there, "WIDTH_GRR", 1.5)], cwd=REPO, env=env,
                   check=True, stdout=subprocess.DEVNULL)
    for name in DETERMINISTIC + ("frames.csv",):
        assert (here / name).read_bytes() == (there / name).read_bytes(), f"{name} differs between processes"
