"""Running a suite's episodes: in worker processes, or in this process for jobs=1.

Workers are spawned (never forked: a forked MuJoCo/EGL context is unusable), each with
one render thread and one torch thread. This module imports neither mujoco nor torch at
import time, so a worker sets its thread environment before they load.
"""
from __future__ import annotations

import json
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from sim.regress.suites import ORACLE, Job

WORKER_ENV = {"LP_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}


@dataclass(frozen=True)
class Outcome:
    """A finished episode: its metrics.json and timing.json, or the one-line error that
    ended it; ``attempts`` > 1 when a lost worker made it run again."""

    job: Job
    metrics: dict | None
    error: str | None
    timing: dict | None = None
    attempts: int = 1


def one_line(exc: BaseException) -> str:
    """``Type: message`` on one line."""
    return f"{type(exc).__name__}: {' '.join(str(exc).split()) or '(no message)'}"


def lost(job: Job, exc: BaseException) -> Outcome:
    """The outcome of an episode whose worker failed (e.g. killed by a signal)."""
    return Outcome(job, None, "worker failed: " + one_line(exc))


def init_worker() -> None:
    """Thread and render settings of a worker process (before mujoco or onnxruntime load;
    torch descriptors set their own thread count)."""
    os.environ.update(WORKER_ENV)
    os.environ.setdefault("MUJOCO_GL", "egl")


def run_job(job: Job, out: Path) -> Outcome:
    """Run one episode into ``out/episodes/<name>``; any exception becomes its error."""
    from mpf.variants import variant_config
    from sim.episode import run_episode

    try:
        pipeline = None if job.variant == ORACLE else variant_config(job.variant)
        metrics, timing = run_episode(job.scenario, out / "episodes" / job.name, job.seconds, job.seed,
                                      overwrite=True, progress=False, pipeline=pipeline,
                                      pipeline_name=None if pipeline is None else job.variant,
                                      scenario_overlay=json.loads(job.overlay) if job.overlay else None,
                                      overlay_name=f"fault {job.fault}")
        return Outcome(job, metrics, None, timing)
    except Exception as exc:  # noqa: BLE001 - an episode's failure is reported, not raised
        return Outcome(job, None, one_line(exc))


def run_jobs(jobs: list[Job], out: Path, workers: int) -> Iterator[Outcome]:
    """Outcomes in completion order; ``workers`` = 1 runs in this process."""
    if workers == 1:
        for job in jobs:
            yield run_job(job, out)
        return
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(min(workers, len(jobs)), mp_context=context, initializer=init_worker) as pool:
        futures = {pool.submit(run_job, job, out): job for job in jobs}
        for future in as_completed(futures):
            try:
                yield future.result()
            except Exception as exc:  # noqa: BLE001 - e.g. a worker killed by a signal
                yield lost(futures[future], exc)
