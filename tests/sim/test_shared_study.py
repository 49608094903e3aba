"""`mpf tune --storage postgresql://...`: a real PostgreSQL 15 server on loopback (started
and stopped here, as an unprivileged user) shared by two `mpf tune` processes, and a
crashed worker's trial failed by its missing heartbeat and retried with its parameters."""
from __future__ import annotations

import os
import pwd
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import optuna
import psycopg
import pytest
import yaml
from optuna.trial import TrialState

from mpf.cli import EXIT_BAD_INPUT, main
from sim.tune import storage
from sim.tune.report import tune
from sim.tune.space import load_space
from sim.tune.study import TuneSettings, open_study
from tests.sim import scenes

PG_BIN = Path("/usr/lib/postgresql/15/bin")
USER = "nobody"
"""initdb and postgres refuse to run as root."""
RANGES = {"parameters": {"controller.distance_pid.kp": {"low": 0.1, "high": 3.0},
                         "controller.heading_pid.kp": {"low": 0.3, "high": 4.0}}}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _as_user(*argv: str) -> list[str]:
    return list(argv) if os.geteuid() != 0 else ["runuser", "-u", USER, "--", *argv]


@pytest.fixture(scope="module")
def server():
    """A PostgreSQL server on 127.0.0.1:<free port> with a temporary data directory;
    yields the URL prefix postgresql://postgres@127.0.0.1:PORT/."""
    if not (PG_BIN / "initdb").exists():
        pytest.fail(f"{PG_BIN}/initdb missing: apt-get install postgresql-15 (make setup does)")
    top = Path(tempfile.mkdtemp(prefix="mpf-pg-"))
    data = top / "data"
    if os.geteuid() == 0:
        os.chmod(top, 0o755)
        os.chown(top, pwd.getpwnam(USER).pw_uid, -1)
    port = _free_port()
    subprocess.run(_as_user(str(PG_BIN / "initdb"), "-D", str(data), "-U", "postgres", "--auth=trust", "-E", "UTF8"),
                   check=True, capture_output=True)
    subprocess.run(_as_user(str(PG_BIN / "pg_ctl"), "-D", str(data), "-l", str(top / "log"), "-w", "-o",
                            f"-h 127.0.0.1 -p {port} -k {top} -c fsync=off", "start"), check=True, capture_output=True)
    try:
        yield f"postgresql://postgres@127.0.0.1:{port}/"
    finally:
        subprocess.run(_as_user(str(PG_BIN / "pg_ctl"), "-D", str(data), "-m", "immediate", "stop"),
                       capture_output=True)
        shutil.rmtree(top, ignore_errors=True)


@pytest.fixture
def database(server, request):
    """A new database on the server; its URL."""
    name = "t_" + request.node.name.lower().replace("[", "_").replace("]", "").replace("-", "_")[:50]
    with psycopg.connect(server + "postgres", autocommit=True) as connection:
        connection.execute(f'DROP DATABASE IF EXISTS "{name}"')
        connection.execute(f'CREATE DATABASE "{name}"')
    return server + name


@pytest.fixture
def files(tmp_path):
    """A 5 s open-arena scene (the target walks away) and a two-gain range file."""
    scene = scenes.write(tmp_path, scenes.scenario(
        [scenes.person("tina", 2.0, 0.0, body="cylinder", path=[{"to": [6.0, 0.5], "speed": 0.7}])], duration=5.0))
    ranges = tmp_path / "ranges.yaml"
    ranges.write_text(yaml.safe_dump(RANGES))
    return scene, ranges


def test_two_tune_processes_share_one_study_and_every_trial_is_there_once(tmp_path, database, files):
    scene, ranges = files
    argv = [sys.executable, "-m", "mpf.cli", "tune", "--study", "shared", "--scenarios", str(scene),
            "--trials", "8", "--params", str(ranges), "--seeds", "1", "--holdout-seeds", "1", "--storage", database]
    workers = [subprocess.Popen(argv, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
               for _ in range(2)]
    logs = [w.communicate(timeout=300)[0] for w in workers]
    assert [w.returncode for w in workers] == [0, 0], logs
    trials = optuna.load_study(study_name="shared", storage=database).get_trials()
    assert [t.state for t in trials] == [TrialState.COMPLETE] * 8
    assert sorted(t.number for t in trials) == list(range(8))
    ran = sorted(int(line.split("trial ")[1].split(":")[0]) for log in logs for line in log.splitlines()
                 if line.startswith("[worker 0] trial "))
    assert ran == list(range(8)), logs  # each trial ran in exactly one of the two processes
    assert all("[worker 0] trial " in log for log in logs), logs  # both took trials
    assert trials[0].user_attrs["baseline"]
    assert (tmp_path / "runs" / "tune" / "shared" / "best.yaml").exists()


def test_a_crashed_workers_trial_is_failed_by_its_heartbeat_and_retried(tmp_path, database, files, monkeypatch):
    monkeypatch.setattr(storage, "HEARTBEAT_S", 1)
    monkeypatch.setattr(storage, "GRACE_S", 2)
    scene, ranges = files
    settings = TuneSettings(study="crash", scenarios=(str(scene),), trials=1, space=load_space(ranges),
                            storage=database, seeds=1, holdout_seeds=1)
    monkeypatch.chdir(tmp_path)
    storage.open_store(database, "crash").take(open_study(settings))  # the baseline; its worker then dies
    time.sleep(storage.GRACE_S + 1)
    summary = tune(settings)
    trials = optuna.load_study(study_name="crash", storage=database).get_trials()
    assert [t.state for t in trials] == [TrialState.FAIL, TrialState.COMPLETE]
    assert trials[1].system_attrs["failed_trial"] == 0 and trials[1].user_attrs["baseline"]
    assert trials[1].params == trials[0].system_attrs["fixed_params"] and summary["completed_trials"] == 1
    assert summary["files"]["storage"] == database


@pytest.mark.parametrize("url, message", [
    ("mysql://u@h/db", "--storage: 'mysql://u@h/db' is not allowed; the database URL starts with postgresql://"),
    ("postgresql://u@127.0.0.1:1", "names no database"),
    ("postgresql://u:secret@127.0.0.1:1/db", "--storage: cannot open postgresql://u:***@127.0.0.1:1/db: "),
])
def test_a_bad_storage_url_is_a_one_line_error(tmp_path, files, capsys, monkeypatch, url, message):
    scene, ranges = files
    monkeypatch.chdir(tmp_path)
    code = main(["tune", "--study", "s", "--scenarios", str(scene), "--trials", "1", "--params", str(ranges),
                 "--storage", url])
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT and message in err and err.count("\n") == 1 and "secret" not in err, err
    assert not (tmp_path / "runs").exists()
