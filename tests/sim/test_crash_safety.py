"""Crash safety: a pipeline episode killed with SIGKILL at a seeded random moment leaves
its ground-truth, frame and timing logs complete up to at most one sim second before the kill;
the next run into the folder refuses or starts clean; summaries are written atomically."""
import csv
import io
import json
import os
import random
import re
import signal
import subprocess
import sys
import time
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

from mpf.cli import main
from mpf.logio import write_json_atomic

REPO = Path(__file__).resolve().parents[2]
KILL_SEED = 20261214
FRAME_PERIOD_S = 1 / 15
"""Frame period of the default scenario's camera (15 Hz)."""
DRIVER = """
import os, sys
import sim.backend
from mpf.cli import main

next_event = sim.backend.SimRobot.next_event

def reporting(self):
    event = next_event(self)
    os.write(1, f"{self.now():.6f}\\n".encode())  # unbuffered: survives SIGKILL
    return event

sim.backend.SimRobot.next_event = reporting
sys.exit(main(sys.argv[1:]))
"""
"""``mpf`` with the sim time of each event (frame or control tick) reported on stdout:
the last line read after the kill bounds the sim time the episode reached (to within
one event, less than a frame period)."""


def read_log(path: Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="", encoding="utf-8") as f:
        header, *rows = list(csv.reader(f))
    return header, rows


def kill_at_random_moment(out: Path) -> float:
    """Run a WIDTH_GRR episode into ``out``, SIGKILL it at a seeded random sim time plus
    a random wall delay, and return the last sim time it reported."""
    rng = random.Random(KILL_SEED)
    kill_after, extra_delay = rng.uniform(1.0, 2.5), rng.uniform(0.0, 0.3)
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    proc = subprocess.Popen([sys.executable, "-c", DRIVER, "run", "default", "--pipeline", "WIDTH_GRR",
                             "--out", str(out), "--quiet", "--seconds", "10"],
                            cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    reported = []
    try:
        for line in proc.stdout:  # blocks on the pipe: an event, not a sleep
            reported.append(float(line))
            if reported[-1] >= kill_after:
                break
        time.sleep(extra_delay)  # land anywhere inside a frame, not just after a report
        proc.send_signal(signal.SIGKILL)
        reported += [float(line) for line in proc.stdout.read().split()]
    finally:
        proc.kill()
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    assert reported and reported[-1] >= kill_after, "the episode ended before the kill"
    return reported[-1]


def test_a_killed_pipeline_run_keeps_both_logs_and_the_next_run_never_mixes(tmp_path):
    out = tmp_path / "run"
    reached = kill_at_random_moment(out) + FRAME_PERIOD_S

    header, rows = read_log(out / "groundtruth.csv")
    assert rows and all(len(r) == len(header) for r in rows)
    assert [int(r[header.index("frame")]) for r in rows] == list(range(len(rows)))
    assert float(rows[-1][header.index("t")]) >= reached - 1.0
    header, frames = read_log(out / "frames.csv")
    assert frames and all(len(r) == len(header) for r in frames)
    delivered = [float(r[header.index("t_delivered")]) for r in frames]
    assert delivered == sorted(delivered) and delivered[-1] >= reached - 1.0
    header, timing = read_log(out / "timing.csv")
    assert timing and all(len(r) == len(header) for r in timing)
    stamps = [r[0] for r in frames]
    assert [r[0] for r in timing] == stamps[:len(timing)] and len(timing) >= len(stamps) - 1  # written in step
    assert sorted(p.name for p in out.iterdir()) == ["frames.csv", "groundtruth.csv", "timing.csv"]  # no summaries

    before = {p.name: p.read_bytes() for p in out.iterdir()}
    err = io.StringIO()
    with redirect_stderr(err), redirect_stdout(io.StringIO()):
        assert main(["run", "default", "--out", str(out), "--seconds", "0.5", "--quiet"]) == 2
    assert re.fullmatch(rf"mpf run: error: {re.escape(str(out))}: holds a previous run "
                        r"\(groundtruth.csv, frames.csv, timing.csv\); use --overwrite or another --out\n",
                        err.getvalue())
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before

    with redirect_stdout(io.StringIO()):
        assert main(["run", "default", "--out", str(out), "--seconds", "0.5", "--quiet", "--overwrite"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["groundtruth.csv", "metrics.json", "plot.png", "timing.json"]  # old logs gone
    header, rows = read_log(out / "groundtruth.csv")
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["controller"] == "oracle" and metrics["frames"] == len(rows)
    assert [int(r[header.index("frame")]) for r in rows] == list(range(len(rows)))
    assert float(rows[-1][header.index("t")]) <= 0.5 + 1e-6


def test_a_summary_write_cut_short_leaves_the_old_file_and_the_next_run_clears_it(tmp_path, monkeypatch):
    out = tmp_path / "run"
    out.mkdir()
    write_json_atomic(out / "metrics.json", {"run": 1})

    def cut(*_):
        raise OSError("disk full")
    with monkeypatch.context() as m:
        m.setattr(os, "replace", cut)
        with pytest.raises(OSError):
            write_json_atomic(out / "metrics.json", {"run": 2})
    assert json.loads((out / "metrics.json").read_text()) == {"run": 1}
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json"]
    (out / "metrics.json.abc123.tmp").write_text('{"run": 3')  # what a SIGKILL mid-write leaves
    (out / "metrics.json").unlink()
    err = io.StringIO()
    with redirect_stderr(err):
        assert main(["run", "default", "--out", str(out), "--seconds", "0.2", "--quiet"]) == 2
    assert "holds a previous run (metrics.json.abc123.tmp)" in err.getvalue()
    with redirect_stdout(io.StringIO()):
        assert main(["run", "default", "--out", str(out), "--seconds", "0.2", "--quiet", "--overwrite"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["groundtruth.csv", "metrics.json", "plot.png", "timing.json"]


def test_leftover_timing_files_alone_count_as_a_previous_run(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    for name in ("timing.csv", "timing.json", "timing.json.k9.tmp"):  # what a run killed late leaves
        (out / name).write_text("x")
        err = io.StringIO()
        with redirect_stderr(err):
            assert main(["run", "default", "--out", str(out), "--seconds", "0.2", "--quiet"]) == 2
        assert f"holds a previous run ({name})" in err.getvalue()
        (out / name).unlink()
    (out / "timing.csv").write_text("t,ms_detect\n")
    with redirect_stdout(io.StringIO()):
        assert main(["run", "default", "--out", str(out), "--seconds", "0.2", "--quiet", "--overwrite"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["groundtruth.csv", "metrics.json", "plot.png", "timing.json"]


SUMMARY_WRITE = re.compile(r"\.write_text\(|\bjson\.dump\(|\byaml\.(safe_)?dump\([^)]*,\s*\w+\)|"
                           r"\bopen\([^)]*[\"'][wa]b?[\"']")
ALLOWED = {("sim/tune/storage.py", 'open(self.folder / "ask.lock", "a")'),
           ("mpf/perception/training/trainer.py", 'open(out / LOG, "a", buffering=1)')}
"""Writes that are not summaries: the tuner's lock file, the descriptor training's
line-buffered per-step log (appended to when a run resumes)."""


def test_summaries_are_written_only_through_the_atomic_helpers():
    found = []
    for folder in ("mpf", "sim", "experiments"):
        for path in sorted((REPO / folder).rglob("*.py")):
            name = str(path.relative_to(REPO))
            if name == "mpf/logio.py":
                continue
            for line in path.read_text().splitlines():
                if SUMMARY_WRITE.search(line) and not any(name == f and s in line for f, s in ALLOWED):
                    found.append(f"{name}: {line.strip()}")
    assert not found, "write summaries with mpf.logio.write_text_atomic/write_json_atomic:\n" + "\n".join(found)
