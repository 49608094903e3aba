"""Where a suite's episodes run: ``local`` worker processes, or a Dask distributed cluster.

An engine is a function ``(jobs, out) -> Iterator[Outcome]`` yielding outcomes in
completion order; sim.regress.command turns them into the same report either way.
On ``dask`` each episode is one task running sim.regress.runner.run_job on a worker
(one thread per worker process). A worker lost mid-episode (killed, machine gone) makes
the scheduler run its episodes again elsewhere (up to distributed's
``scheduler.allowed-failures``, default 3, then the episode fails with KilledWorker); an
episode that raised on the worker is resubmitted ``RETRIES`` times. Every start is logged
as an event, so an outcome knows how many attempts it took. distributed is imported only
when the dask engine is used.
"""
from __future__ import annotations

import collections
import dataclasses
import re
import uuid
from functools import partial
from pathlib import Path
from typing import Callable, Iterator

from mpf.configio import ConfigError, MissingExtra
from sim.regress.runner import Outcome, init_worker, lost, run_job, run_jobs
from sim.regress.suites import Job

Engine = Callable[[list[Job], Path], Iterator[Outcome]]
ENGINES = ("local", "dask")
RETRIES = 2
"""Resubmissions of a task that raised on its worker (run_job itself never raises)."""
CONNECT_TIMEOUT = "10s"
"""How long to wait for the scheduler at --address."""
START_TOPIC = "mpf-regress-start"
"""Dask event topic: ``{"run": run id, "episode": name, "worker": address}`` at every start
of an episode."""
ADDRESS = re.compile(r"^((tcp|tls|ws|wss)://)?[A-Za-z0-9_.\-\[\]:]+:\d{1,5}$")


def make_engine(name: str, jobs: int, address: str | None = None) -> Engine:
    """The engine ``name`` with ``jobs`` local workers (dask without ``address``: a
    LocalCluster of ``jobs`` processes; with it, the cluster's scheduler there)."""
    if name not in ENGINES:
        raise ConfigError("--engine", "", f"{name!r} is not allowed; use one of {', '.join(ENGINES)}")
    if name == "local":
        if address is not None:
            raise ConfigError("--address", "", "needs --engine dask")
        return partial(run_jobs, workers=jobs)
    if address is not None and not ADDRESS.match(address):
        raise ConfigError("--address", "", f"{address!r} is not allowed; use tcp://HOST:PORT")
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise MissingExtra("mpf regress --engine dask", "cluster", "distributed") from None
    return partial(run_dask, address=address, workers=jobs)


def _episode_task(job: Job, out: Path, run: str) -> Outcome:
    """run_job on a Dask worker, logging its start first."""
    from distributed import get_worker

    init_worker()
    worker = get_worker()
    worker.log_event(START_TOPIC, {"run": run, "episode": job.name, "worker": worker.address})
    return run_job(job, out)


def _client(address: str | None, workers: int):
    """A Client of the scheduler at ``address``, or of a new LocalCluster."""
    from distributed import Client, LocalCluster

    if address is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        return Client(cluster, set_as_default=False), cluster
    try:
        return Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False), None
    except (OSError, TimeoutError) as exc:
        raise ConfigError("--address", "", f"no Dask scheduler reachable at {address} "
                          f"({' '.join(str(exc).split())})") from None


def run_dask(jobs: list[Job], out: Path, address: str | None, workers: int) -> Iterator[Outcome]:
    """Outcomes in completion order, each episode one task; ``out`` must be the same
    path on every worker (a shared file system) for the episodes' folders to land together."""
    from distributed import as_completed

    client, cluster = _client(address, workers)
    run = uuid.uuid4().hex
    starts: collections.Counter = collections.Counter()

    def started(event: tuple) -> None:
        if event[1]["run"] == run:
            starts[event[1]["episode"]] += 1

    client.subscribe_topic(START_TOPIC, started)
    try:
        futures = {client.submit(_episode_task, job, out.resolve(), run, key=f"{job.name}-{run}",
                                 retries=RETRIES, pure=False): job
                   for job in jobs}
        for future in as_completed(futures, loop=client.loop):
            job = futures[future]
            try:
                outcome = future.result()
            except Exception as exc:  # noqa: BLE001 - KilledWorker: lost too many workers
                outcome = lost(job, exc)
            yield dataclasses.replace(outcome, attempts=max(1, starts[job.name]))
    finally:
        client.unsubscribe_topic(START_TOPIC)
        client.close()
        if cluster is not None:
            cluster.close()
