"""A persistent, resumable Optuna study over pipeline parameters (``mpf tune``).

The study lives in ``<storage>/<study>/journal.log`` (Optuna's JournalStorage on a
file; safe for several processes). Workers take trials under a file lock until the
study holds ``trials`` completed (or live running) trials, so a killed run resumes
with its finished trials kept, and ``--jobs 2`` runs two processes on one study.
A running trial whose process is gone (a killed run) is marked failed and replaced.
Each trial samples with a TPE sampler seeded from (seed, trial number): the same trial
order gives the same parameters. A new study's first trial is the base config's own
values (the defaults), so the history starts from them.
"""
from __future__ import annotations

import dataclasses
import fcntl
import hashlib
import json
import multiprocessing
import os
import re
import socket
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import optuna
from optuna.storages.journal import JournalFileBackend, JournalStorage
from optuna.trial import TrialState

from mpf.configio import ConfigError
from mpf.pipeline import PipelineConfig
from mpf.variants import load_pipeline_config
from sim.tune.objective import COMPONENTS, components, cost, full_traces, state_traces
from sim.tune.space import SearchSpace, apply

DEFAULT_VARIANT = "WIDTH_GRR"
"""Pipeline variant the base config starts from (a --config file may name another)."""
HOLDOUT_SEED0 = 1000
"""Held-out seeds are HOLDOUT_SEED0 .. HOLDOUT_SEED0 + K - 1; tuning seeds are 0 .. K - 1."""
MAX_TUNING_SEEDS = 100
"""Tuning seeds stay below 100: seeds 100.. are the reported tables' (experiments/paper_results.py)."""
STARTUP_TRIALS = 5
"""Random trials before TPE models the history."""
STUDY_NAME = re.compile(r"^[A-Za-z0-9_.-]+$")


@dataclass(frozen=True)
class TuneSettings:
    """Everything a study depends on; ``config`` is the base pipeline YAML (None: defaults)."""

    study: str
    scenarios: tuple[str, ...]
    trials: int
    space: SearchSpace
    config: Path | None = None
    storage: Path = Path("runs/tune")
    jobs: int = 1
    mode: Literal["state", "full"] = "state"
    seeds: int = 3
    holdout_seeds: int = 3
    seconds: float | None = None
    seed: int = 0
    physics: Literal["kinematic", "mujoco"] = "kinematic"
    """World of the state mode (sim.tune.objective.state_traces)."""

    @property
    def folder(self) -> Path:
        return self.storage / self.study

    def base(self) -> PipelineConfig:
        return load_pipeline_config(DEFAULT_VARIANT, self.config)

    def tuning_seeds(self) -> list[int]:
        return list(range(self.seeds))

    def heldout_seeds(self) -> list[int]:
        return list(range(HOLDOUT_SEED0, HOLDOUT_SEED0 + self.holdout_seeds))


def evaluate(settings: TuneSettings, config: PipelineConfig, seeds: list[int]) -> dict[str, float]:
    """Mean cost J and mean components over every (scenario, seed) episode."""
    parts = []
    for scenario in settings.scenarios:
        if settings.mode == "state":
            traces = state_traces(scenario, seeds, config, settings.space.state_noise, settings.seconds,
                                  settings.physics)
        else:
            traces = full_traces(scenario, seeds, config, settings.seconds)
        parts.extend(components(t, settings.space.objective) for t in traces)
    result = {"cost": float(np.mean([cost(p, settings.space.objective) for p in parts]))}
    result.update({name: float(np.mean([p[name] for p in parts])) for name in COMPONENTS})
    return result


def parameter_values(config: PipelineConfig, paths: list[str]) -> dict[str, Any]:
    """The current values of dotted ``paths`` in ``config``."""
    values = {}
    for path in paths:
        node: Any = config
        for name in path.split("."):
            node = getattr(node, name)
        values[path] = node
    return values


def _storage(settings: TuneSettings) -> JournalStorage:
    return JournalStorage(JournalFileBackend(str(settings.folder / "journal.log")))


def _fingerprint(settings: TuneSettings) -> dict:
    """What the objective depends on; a study refuses to resume under other settings."""
    return {"scenarios": list(settings.scenarios), "mode": settings.mode, "seeds": settings.seeds,
            "physics": settings.physics if settings.mode == "state" else None,
            "seconds": settings.seconds, "parameters": [p.describe() for p in settings.space.params],
            "state_noise": dataclasses.asdict(settings.space.state_noise),
            "objective": dataclasses.asdict(settings.space.objective),
            "base_config": hashlib.sha256(repr(settings.base()).encode()).hexdigest()[:16]}


def open_study(settings: TuneSettings) -> optuna.Study:
    """Create the study (first trial: the base config's values) or check and load it."""
    settings.folder.mkdir(parents=True, exist_ok=True)
    storage = _storage(settings)
    fingerprint = json.loads(json.dumps(_fingerprint(settings)))
    study = optuna.create_study(storage=storage, study_name=settings.study, direction="minimize",
                                load_if_exists=True)
    stored = study.user_attrs.get("settings")
    if stored is None:
        study.set_user_attr("settings", fingerprint)
        base = parameter_values(settings.base(), [p.path for p in settings.space.params])
        inside = {p.path: base[p.path] for p in settings.space.params if p.contains(base[p.path])}
        study.enqueue_trial(inside, user_attrs={"baseline": True})
    elif stored != fingerprint:
        changed = ", ".join(k for k in fingerprint if stored.get(k) != fingerprint[k])
        raise ConfigError(f"--study {settings.study}", "", f"exists in {settings.folder} with other "
                          f"settings ({changed}); use another --study or --storage")
    return study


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


def _take_trial(settings: TuneSettings, storage: JournalStorage) -> optuna.Trial | None:
    """Under the study's lock: fail dead running trials, then ask for a new trial unless
    the study already holds ``trials`` completed or live ones."""
    with open(settings.folder / "ask.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        study = optuna.load_study(study_name=settings.study, storage=storage)
        trials = study.get_trials(deepcopy=False)
        for t in trials:
            if t.state is TrialState.RUNNING and not _alive(t.user_attrs.get("process")):
                study.tell(t.number, state=TrialState.FAIL)
                if "fixed_params" in t.system_attrs:  # an enqueued trial (the baseline): queue it again
                    study.enqueue_trial(t.system_attrs["fixed_params"],
                                        user_attrs={k: v for k, v in t.user_attrs.items() if k != "process"})
        trials = study.get_trials(deepcopy=False)
        if sum(t.state in (TrialState.COMPLETE, TrialState.RUNNING) for t in trials) >= settings.trials:
            return None
        seed = int(np.random.SeedSequence([settings.seed, len(trials)]).generate_state(1)[0])
        sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=STARTUP_TRIALS)
        trial = optuna.load_study(study_name=settings.study, storage=storage, sampler=sampler).ask()
        trial.set_user_attr("process", _process_token())
        return trial


def run_worker(settings: TuneSettings, worker: int = 0) -> None:
    """Run trials until the study holds ``settings.trials`` of them."""
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = _storage(settings)
    base = settings.base()
    while (trial := _take_trial(settings, storage)) is not None:
        start = time.perf_counter()
        try:
            values = {p.path: p.suggest(trial) for p in settings.space.params}
            result = evaluate(settings, apply(base, values), settings.tuning_seeds())
        except BaseException:
            trial.study.tell(trial, state=TrialState.FAIL)
            raise
        for name, value in result.items():
            trial.set_user_attr(name, value)
        trial.study.tell(trial, result["cost"])
        print(f"[worker {worker}] trial {trial.number}: cost {result['cost']:.4f} "
              f"({time.perf_counter() - start:.1f} s)", flush=True)


def run_workers(settings: TuneSettings) -> None:
    """``settings.jobs`` workers on the study: this process and jobs - 1 spawned ones."""
    context = multiprocessing.get_context("spawn")
    children = [context.Process(target=run_worker, args=(settings, i), daemon=True)
                for i in range(1, settings.jobs)]
    for child in children:
        child.start()
    try:
        run_worker(settings, 0)
    finally:
        for child in children:
            child.join()
    failed = [i for i, c in enumerate(children, 1) if c.exitcode != 0]
    if failed:
        raise RuntimeError(f"tuning worker(s) {failed} failed; see their traceback above")


def check_settings(settings: TuneSettings) -> None:
    """Reject bad command-line values before anything is written."""
    from sim.scenario import load_scenario

    if not STUDY_NAME.match(settings.study):
        raise ConfigError("--study", "", f"{settings.study!r} is not allowed; use letters, digits, _ . -")
    for flag, value in (("--trials", settings.trials), ("--jobs", settings.jobs),
                        ("--seeds", settings.seeds), ("--holdout-seeds", settings.holdout_seeds)):
        if value < 1:
            raise ConfigError(flag, "", f"{value} is not allowed; need at least 1")
    if settings.seeds > MAX_TUNING_SEEDS:
        raise ConfigError("--seeds", "", f"{settings.seeds} is not allowed; at most {MAX_TUNING_SEEDS} "
                          "(seeds 100.. are evaluation seeds)")
    if settings.seconds is not None and not settings.seconds > 0:
        raise ConfigError("--seconds", "", f"{settings.seconds} is not allowed; need a positive number")
    if not settings.scenarios:
        raise ConfigError("--scenarios", "", "need at least one scenario")
    for scenario in settings.scenarios:
        follow = load_scenario(scenario)[0].follow
        if settings.seconds is not None and settings.seconds <= follow.start_after:
            raise ConfigError("--seconds", "", f"{settings.seconds} is not allowed; scenario {scenario} "
                              f"holds the robot for its first {follow.start_after} s")
    settings.base()
