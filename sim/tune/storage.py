"""Where a study lives: a journal file in a folder (workers on one machine) or a PostgreSQL
database (workers on many machines).

Either store gives the Optuna storage, a lock that serialises taking trials, the failing of
dead workers' running trials and what keeps a running trial alive. A journal trial carries
its process (host:pid:start time) and is failed when that process is gone (other hosts'
are taken as alive). A database trial sends a heartbeat every HEARTBEAT_S; one silent for
GRACE_S is failed by Optuna and queued again with its parameters
(RetryHeartbeatStaleTrialCallback). The database path needs the [cluster] extra (psycopg), imported
only here and only then.
"""
from __future__ import annotations

import contextlib
import fcntl
import os
import socket
import threading
import warnings
from pathlib import Path
from typing import Iterator

import optuna
from optuna.storages.journal import JournalFileBackend, JournalStorage
from optuna.trial import TrialState

from mpf.configio import ConfigError, MissingExtra

DATABASE_SCHEMES = ("postgresql", "postgresql+psycopg")
"""URL schemes of --storage that name a database (both go through psycopg 3)."""
HEARTBEAT_S = 5
"""Seconds between a running database trial's heartbeats."""
GRACE_S = 20
"""Seconds without a heartbeat after which a database trial counts as crashed."""
MAX_RETRY = 3
"""Times a crashed trial is queued again with its parameters."""


def is_database(storage: str | Path) -> bool:
    """Whether --storage is a URL (a database; checked by DatabaseStore) rather than a folder."""
    return "://" in str(storage)


def _process_token() -> str:
    """host:pid:start-time of this process (a reused pid has another start time)."""
    pid = os.getpid()
    with open(f"/proc/{pid}/stat", encoding="ascii") as f:
        start = f.read().rsplit(")", 1)[1].split()[19]
    return f"{socket.gethostname()}:{pid}:{start}"


def _alive(token: str | None) -> bool:
    if token is None:
        return False
    host, pid, start = token.rsplit(":", 2)
    if host != socket.gethostname():
        return True  # cannot tell: assume another machine still runs it
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as f:
            return f.read().rsplit(")", 1)[1].split()[19] == start
    except (FileNotFoundError, IndexError):
        return False


class JournalStore:
    """``<folder>/journal.log`` (Optuna's JournalStorage on a file), locked with flock."""

    def __init__(self, folder: Path):
        self.folder = folder
        folder.mkdir(parents=True, exist_ok=True)
        self.storage = JournalStorage(JournalFileBackend(str(folder / "journal.log")))

    def describe(self) -> str:
        return str(self.folder / "journal.log")

    @contextlib.contextmanager
    def lock(self) -> Iterator[None]:
        with open(self.folder / "ask.lock", "a") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            yield

    def take(self, study: optuna.Study) -> optuna.Trial:
        """A new trial of ``study``, marked with this process."""
        trial = study.ask()
        trial.set_user_attr("process", _process_token())
        return trial

    def fail_dead(self, study: optuna.Study) -> None:
        """Fail running trials whose process is gone; an enqueued one (the baseline) is queued again."""
        for t in study.get_trials(deepcopy=False):
            if t.state is TrialState.RUNNING and not _alive(t.user_attrs.get("process")):
                study.tell(t.number, state=TrialState.FAIL)
                if "fixed_params" in t.system_attrs:
                    study.enqueue_trial(t.system_attrs["fixed_params"],
                                        user_attrs={k: v for k, v in t.user_attrs.items() if k != "process"})

    @contextlib.contextmanager
    def running(self, trial: optuna.Trial) -> Iterator[None]:
        yield  # liveness is the claiming process's


class DatabaseStore:
    """Optuna's RDBStorage on PostgreSQL through psycopg 3, with heartbeats; trials are
    taken under a PostgreSQL advisory lock (released by the server if a worker dies)."""

    def __init__(self, url: str, study: str):
        try:
            import psycopg
            from sqlalchemy.engine import make_url
            from sqlalchemy.exc import ArgumentError, SQLAlchemyError
        except ImportError:
            raise MissingExtra("mpf tune --storage postgresql://...", "cluster", "psycopg") from None
        try:
            parsed = make_url(url)
        except ArgumentError:
            raise ConfigError("--storage", "", f"{url!r} is not a database URL; use "
                              "postgresql://USER:PASSWORD@HOST:PORT/DATABASE") from None
        self.shown = parsed.render_as_string(hide_password=True)
        if parsed.drivername not in DATABASE_SCHEMES:
            raise ConfigError("--storage", "", f"{self.shown!r} is not allowed; the database URL "
                              f"starts with {' or '.join(s + '://' for s in DATABASE_SCHEMES)}")
        if not parsed.database:
            raise ConfigError("--storage", "", f"{self.shown!r} names no database; use "
                              "postgresql://USER:PASSWORD@HOST:PORT/DATABASE")
        self.conninfo = parsed.set(drivername="postgresql").render_as_string(hide_password=False)
        self.key = f"mpf-tune:{study}"
        try:
            with self.lock(), warnings.catch_warnings():  # the lock: one process creates the tables
                warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
                self.storage = optuna.storages.RDBStorage(
                    parsed.set(drivername="postgresql+psycopg").render_as_string(hide_password=False),
                    heartbeat_interval=HEARTBEAT_S, grace_period=GRACE_S,
                    heartbeat_stale_trial_callback=optuna.storages.RetryHeartbeatStaleTrialCallback(MAX_RETRY))
        except (psycopg.Error, SQLAlchemyError) as exc:
            first = (str(getattr(exc, "orig", None) or exc).strip().splitlines() or ["(no message)"])[0]
            raise ConfigError("--storage", "", f"cannot open {self.shown}: {first}") from None

    def describe(self) -> str:
        return self.shown

    @contextlib.contextmanager
    def lock(self) -> Iterator[None]:
        import psycopg

        with psycopg.connect(self.conninfo, autocommit=True) as connection:
            connection.execute("SELECT pg_advisory_lock(hashtext(%s))", (self.key,))
            try:
                yield
            finally:
                connection.execute("SELECT pg_advisory_unlock(hashtext(%s))", (self.key,))

    def take(self, study: optuna.Study) -> optuna.Trial:
        """A new trial of ``study`` with its first heartbeat (this module sends the
        heartbeats, so Optuna's warning that they are meant for Study.optimize is off)."""
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", "Heartbeat of storage is supposed to be used with Study.optimize")
            trial = study.ask()
        self.storage.record_heartbeat(self._trial_id(trial))
        return trial

    def fail_dead(self, study: optuna.Study) -> None:
        """Fail trials without a heartbeat for GRACE_S; the callback queues each again."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            optuna.storages.fail_stale_trials(study)

    @contextlib.contextmanager
    def running(self, trial: optuna.Trial) -> Iterator[None]:
        """A heartbeat every HEARTBEAT_S while the trial runs."""
        trial_id, stop = self._trial_id(trial), threading.Event()

        def beat() -> None:
            while not stop.wait(HEARTBEAT_S):
                self.storage.record_heartbeat(trial_id)

        beat = threading.Thread(target=beat, daemon=True)
        beat.start()
        try:
            yield
        finally:
            stop.set()
            beat.join()

    def _trial_id(self, trial: optuna.Trial) -> int:
        study_id = self.storage.get_study_id_from_name(trial.study.study_name)
        return self.storage.get_trial_id_from_study_id_trial_number(study_id, trial.number)


def open_store(storage: str | Path, study: str) -> JournalStore | DatabaseStore:
    """The store of ``study`` under --storage (a folder or a postgresql:// URL)."""
    if is_database(storage):
        return DatabaseStore(str(storage), study)
    return JournalStore(Path(storage) / study)
