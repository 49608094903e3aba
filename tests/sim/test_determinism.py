"""Determinism: one scenario, seed and configuration give bit-identical logs and metrics
in two runs, for the oracle controller and every pipeline variant.

Both runs go through ``mpf run`` in this process, one after the other, so state leaking
from one episode into the next (module globals, RNGs, caches) would show up too. The
only values left out of the comparison are wall-clock timings: the ``ms_*`` columns of
frames.csv and TIMING_KEYS of metrics.json.
"""
import csv
import io
import json
from contextlib import redirect_stdout

import pytest

from mpf.cli import main

TIMING_KEYS = ("wall_seconds", "real_time_factor", "sim_ms_per_frame", "ms_per_frame")
"""metrics.json keys measured on the wall clock."""
KINDS = [("oracle", 2.0), ("WIDTH_GRR", 1.5), ("GRR_ST_16", 1.5), ("GRR_SLT_16", 1.5),
         ("WIDTH_CCF", 1.5), ("CCF_16", 1.5), ("HEIGHT_CCF", 2.0)]
"""(controller or pipeline variant, sim seconds): long enough for every Re-ID to leave
its initial state (HEIGHT_CCF picks its target at 1.8 s); a small N fills the sample
sets early."""


def run(out, kind: str, seconds: float) -> None:
    args = ["run", "default", "--out", str(out), "--seconds", str(seconds), "--seed", "5", "--quiet"]
    args += ["--controller", "oracle"] if kind == "oracle" else ["--pipeline", kind]
    with redirect_stdout(io.StringIO()):
        assert main(args) == 0


def without_timings(text: str) -> list[list[str]]:
    header, *rows = list(csv.reader(io.StringIO(text)))
    keep = [i for i, name in enumerate(header) if not name.startswith("ms_")]
    assert len(keep) < len(header)  # the timing columns this strips exist
    return [[row[i] for i in keep] for row in [header, *rows]]


def metrics_without_timings(path) -> dict:
    metrics = json.loads(path.read_text())
    return {k: v for k, v in metrics.items() if k not in TIMING_KEYS}


@pytest.mark.parametrize("kind, seconds", KINDS, ids=[k for k, _ in KINDS])
def test_two_runs_give_identical_logs_and_metrics(tmp_path, kind, seconds):
    first, second = tmp_path / "a", tmp_path / "b"
    run(first, kind, seconds)
    run(second, kind, seconds)
    assert (first / "groundtruth.csv").read_bytes() == (second / "groundtruth.csv").read_bytes()
    a, b = metrics_without_timings(first / "metrics.json"), metrics_without_timings(second / "metrics.json")
    assert a == b
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)  # same floats to the bit
    if kind == "oracle":
        assert not (first / "frames.csv").exists()
        return
    import torch
    assert torch.get_num_threads() == 1  # the run path fixes torch's thread count (reduction order)
    rows = without_timings((first / "frames.csv").read_text())
    assert rows == without_timings((second / "frames.csv").read_text())
    assert len(rows) > 20
    states = {row[rows[0].index("state")] for row in rows[1:]}
    assert states - {"INITIAL"}, f"the Re-ID never left its initial state: {states}"  # it did run
