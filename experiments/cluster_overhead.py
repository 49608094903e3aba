"""The Dask engine's overhead per episode (docs/cluster.md): the same episodes run in this
process (what `--engine local` runs in each worker) and as Dask tasks through the engine's
task function, interleaved on one machine in one run: their wall times, the engine's own
share (client round trip minus the time in the task on the worker) and the round trip of
an empty task.

    python experiments/cluster_overhead.py tcp://127.0.0.1:8786 [--episodes 6] [--seconds 4]
"""
from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from distributed import Client

from sim.regress.engines import _episode_task
from sim.regress.runner import init_worker, run_job
from sim.regress.suites import Job


def _empty(run: str) -> str:
    return run


def _timed_task(job: Job, out: Path) -> float:
    """The engine's task on a worker; its time there (s)."""
    start = time.perf_counter()
    _episode_task(job, out, "overhead")
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("address")
    parser.add_argument("--episodes", type=int, default=6)
    parser.add_argument("--seconds", type=float, default=4.0, help="sim seconds per episode")
    parser.add_argument("--empty-tasks", type=int, default=200)
    args = parser.parse_args()
    init_worker()
    out = Path(tempfile.mkdtemp(prefix="mpf-overhead-"))
    client = Client(args.address, set_as_default=False)
    jobs = [Job("default", "oracle", seed, args.seconds) for seed in range(args.episodes + 1)]
    local, remote, on_worker = [], [], []
    for i, job in enumerate(jobs):  # interleaved; the first pair warms both sides up
        start = time.perf_counter()
        run_job(job, out / "local")
        t_local = time.perf_counter() - start
        start = time.perf_counter()
        t_worker = client.submit(_timed_task, job, out / "dask", pure=False).result()
        t_remote = time.perf_counter() - start
        if i:
            local.append(t_local)
            remote.append(t_remote)
            on_worker.append(t_worker)
        print(f"episode seed {job.seed}: local {t_local:.3f} s, dask {t_remote:.3f} s "
              f"({t_worker:.3f} s of it in the task)", flush=True)
    start = time.perf_counter()
    for i in range(args.empty_tasks):
        client.submit(_empty, str(i), pure=False).result()
    empty = (time.perf_counter() - start) / args.empty_tasks
    mean_local, mean_remote = statistics.mean(local), statistics.mean(remote)
    diffs = [r - l for r, l in zip(remote, local)]
    print(f"{len(local)} episodes of {args.seconds} s: local {mean_local:.3f} s, dask {mean_remote:.3f} s per episode; "
          f"difference {statistics.mean(diffs):+.3f} s (median {statistics.median(diffs):+.3f} s) = "
          f"{100 * statistics.mean(diffs) / mean_local:+.1f} % of an episode")
    engine = statistics.mean(r - w for r, w in zip(remote, on_worker))
    print(f"engine's own share (round trip - time in the task): {1000 * engine:.1f} ms per episode = "
          f"{100 * engine / mean_local:.2f} % of an episode")
    print(f"empty task round trip: {1000 * empty:.2f} ms = {100 * empty / mean_local:.3f} % of an episode")
    client.close()


if __name__ == "__main__":
    main()
