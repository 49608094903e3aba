"""`mpf regress --engine dask` on a real local Dask cluster (2 worker processes, loopback):
the report equals the local run's even when a worker is killed mid-episode."""
from __future__ import annotations

import json
import os
import signal
import sys
import threading

import pytest
import yaml
from distributed import Client, LocalCluster

from mpf.cli import EXIT_BAD_INPUT, main
from sim.regress import engines, run_suite
from sim.regress.engines import START_TOPIC, make_engine

SEEDS = [0, 1]
"""One episode per worker: the killed worker's is run again, the other's must not be."""
SECONDS = 1.0
"""Sim seconds per episode: a few frames are enough for the reports to be compared (the
episode's wall time, with the world's build, still spans the kill: it starts at the first
start event)."""


@pytest.fixture
def suite(tmp_path):
    """A suites and a baseline file of two 1 s oracle episodes on `default`."""
    suites, baseline = tmp_path / "suites.yaml", tmp_path / "baseline.yaml"
    suites.write_text(yaml.safe_dump({"suites": {"s": {"episodes": [
        {"scenario": "default", "variant": "oracle", "seeds": SEEDS, "seconds": SECONDS}]}}}))
    loose = {"value": 0, "better": "lower", "margin": 100}
    baseline.write_text(yaml.safe_dump({"suites": {"s": [{"scenario": "default", "variant": "oracle",
                                                          "metrics": {"collisions": loose}}]}}))
    return {"baseline_file": baseline, "suites_file": suites, "progress": False}


def _kill_the_first_started_worker(client: Client, pids: dict, killed: list, stop: threading.Event) -> None:
    """SIGKILL the worker process that logs the first episode start (its episode is then running)."""
    while not stop.wait(0.05):
        events = client.get_events(START_TOPIC)
        if events:
            start = events[0][1]
            os.kill(pids[start["worker"]], signal.SIGKILL)
            killed.append(start["episode"])
            return


def _episodes(out) -> list[dict]:
    """report.json's episodes without their wall-clock timing and attempt count."""
    report = json.loads((out / "report.json").read_text())
    return [{k: v for k, v in e.items() if k not in ("timing", "attempts")} for e in report["episodes"]]


def test_a_killed_worker_costs_only_its_episode_and_the_report_equals_the_local_one(tmp_path, suite):
    local = run_suite("s", tmp_path / "local", jobs=1, **suite)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster, set_as_default=False) as client:
        pids = client.run(os.getpid)
        killed: list[str] = []
        stop = threading.Event()
        killer = threading.Thread(target=_kill_the_first_started_worker, args=(client, pids, killed, stop))
        killer.start()
        try:
            remote = run_suite("s", tmp_path / "dask", **suite,
                               engine=make_engine("dask", 2, cluster.scheduler_address))
        finally:
            stop.set()
            killer.join()
    assert len(killed) == 1 and local.passed and remote.passed
    assert _episodes(tmp_path / "dask") == _episodes(tmp_path / "local")  # metrics byte-identical
    attempts = {r.outcome.job.name: r.outcome.attempts for r in remote.results}
    assert attempts == {name: 2 if name == killed[0] else 1 for name in attempts}, attempts
    assert f"Retried after a lost worker: {killed[0]} (2 attempts)." in (tmp_path / "dask" / "report.md").read_text()
    assert all(r.outcome.attempts == 1 for r in local.results)


@pytest.mark.parametrize("argv, message", [
    (["--engine", "ray"], "--engine: 'ray' is not allowed; use one of local, dask"),
    (["--address", "tcp://127.0.0.1:1"], "--address: needs --engine dask"),
    (["--engine", "dask", "--address", "not an address"], "--address: 'not an address' is not allowed"),
    (["--engine", "dask", "--address", "tcp://127.0.0.1:1"], "--address: no Dask scheduler reachable at tcp://127.0.0.1:1"),
])
def test_bad_engine_arguments_are_one_line_errors(tmp_path, suite, capsys, monkeypatch, argv, message):
    monkeypatch.setattr(engines, "CONNECT_TIMEOUT", "1s")
    code = main(["regress", "--suite", "s", "--suites-file", str(suite["suites_file"]), "--baseline",
                 str(suite["baseline_file"]), "--out", str(tmp_path / "o"), "--quiet", *argv])
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT and err.startswith(f"mpf regress: error: {message}") and err.count("\n") == 1, err


def test_without_the_cluster_extra_the_error_names_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(ImportError, match=r"mpf regress --engine dask needs the \[cluster\] extra \(distributed"):
        make_engine("dask", 2)
