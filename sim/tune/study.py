"""A persistent, resumable Optuna study over pipeline parameters (``mpf tune``).

The study lives in ``<storage>/<study>/journal.log`` (Optuna's JournalStorage on a
file; safe for several processes on one machine) or in a PostgreSQL database (storage
a postgresql:// URL; processes on many machines): sim.tune.storage. Workers take trials
under the store's lock until the study holds ``trials`` completed trials, so a killed
run resumes with its finished trials kept, and ``--jobs 2`` or several ``mpf tune``
processes run on one study. A running trial whose worker is gone (a killed run) is
marked failed and replaced.
Each trial samples with a TPE sampler seeded from (seed, trial number): the same trial
order gives the same parameters. A new study's first trial is the base config's own
values (the defaults), so the history starts from them.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import multiprocessing
import re
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import optuna
from optuna.trial import TrialState

from mpf.backends.ros.config import RobotNodeConfig
from mpf.configio import ConfigError
from mpf.controller.follow import effective_limits
from mpf.pipeline import PipelineConfig
from mpf.variants import load_pipeline_config
from sim.tune.objective import COMPONENTS, components, cost, full_traces, state_traces
from sim.tune.space import SearchSpace, apply
from sim.tune.storage import DatabaseStore, JournalStore, is_database, open_store

Store = JournalStore | DatabaseStore

DEFAULT_VARIANT = "WIDTH_GRR"
"""Pipeline variant the base config starts from (a --config file may name another)."""
HOLDOUT_SEED0 = 1000
"""Held-out seeds are HOLDOUT_SEED0 .. HOLDOUT_SEED0 + K - 1; tuning seeds are 0 .. K - 1."""
MAX_TUNING_SEEDS = 100
"""Tuning seeds stay below 100: seeds 100.. are the reported tables' (experiments/paper_results.py)."""
STARTUP_TRIALS = 5
"""Random trials before TPE models the history."""
STUDY_NAME = re.compile(r"^[A-Za-z0-9_.-]+$")
DATABASE_FILES = Path("runs/tune")
"""Folder of best.yaml and summary.json of studies in a database."""
WAIT_S = 1.0
"""Poll interval (s) of a worker waiting for the others' last running trials."""


@dataclass(frozen=True)
class TuneSettings:
    """Everything a study depends on; ``config`` is the base pipeline YAML (None: defaults)."""

    study: str
    scenarios: tuple[str, ...]
    trials: int
    space: SearchSpace
    config: Path | None = None
    storage: Path | str = Path("runs/tune")
    """Folder of the studies' journals, or a postgresql:// URL (sim.tune.storage)."""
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
        """The study's files: ``<storage>/<study>``; with a database, ``runs/tune/<study>``."""
        return (DATABASE_FILES if is_database(self.storage) else Path(self.storage)) / self.study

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


def baseline_values(config: PipelineConfig, paths: list[str]) -> dict[str, Any]:
    """The values of dotted ``paths`` that ``config`` runs with: its own, and for a controller
    limit left null (meaning the robot's), the robot's limit of the tuning episodes."""
    values = parameter_values(config, paths)
    limits = effective_limits(config.controller, RobotNodeConfig().safety)
    for path, value in values.items():
        group, _, name = path.rpartition(".")
        if value is None and group == "controller" and hasattr(limits, name):
            values[path] = getattr(limits, name)
    return values


def _fingerprint(settings: TuneSettings) -> dict:
    """What the objective depends on; a study refuses to resume under other settings."""
    return {"scenarios": list(settings.scenarios), "mode": settings.mode, "seeds": settings.seeds,
            "physics": settings.physics if settings.mode == "state" else None,
            "seconds": settings.seconds, "parameters": [p.describe() for p in settings.space.params],
            "state_noise": dataclasses.asdict(settings.space.state_noise),
            "objective": dataclasses.asdict(settings.space.objective),
            "base_config": hashlib.sha256(repr(settings.base()).encode()).hexdigest()[:16]}


def open_study(settings: TuneSettings) -> optuna.Study:
    """Create the study (first trial: the base config's values) or check and load it,
    under the store's lock (several processes may open it at once)."""
    settings.folder.mkdir(parents=True, exist_ok=True)
    store = open_store(settings.storage, settings.study)
    fingerprint = json.loads(json.dumps(_fingerprint(settings)))
    with store.lock():
        study = optuna.create_study(storage=store.storage, study_name=settings.study, direction="minimize",
                                    load_if_exists=True)
        stored = study.user_attrs.get("settings")
        if stored is None:
            study.set_user_attr("settings", fingerprint)
            base = baseline_values(settings.base(), [p.path for p in settings.space.params])
            inside = {p.path: base[p.path] for p in settings.space.params if p.contains(base[p.path])}
            study.enqueue_trial(inside, user_attrs={"baseline": True})
    if stored is not None and stored != fingerprint:
        changed = ", ".join(k for k in fingerprint if stored.get(k) != fingerprint[k])
        raise ConfigError(f"--study {settings.study}", "", f"exists in {settings.storage} with other "
                          f"settings ({changed}); use another --study or --storage")
    return study


def _take_trial(settings: TuneSettings, store: Store) -> optuna.Trial | None:
    """Under the study's lock: fail dead running trials, then ask for a new trial while the
    study holds fewer than ``trials`` completed or running ones; None once ``trials`` are
    completed (until then, wait for the running ones: a crashed one is replaced)."""
    while True:
        with store.lock():
            study = optuna.load_study(study_name=settings.study, storage=store.storage)
            store.fail_dead(study)
            trials = study.get_trials(deepcopy=False)
            done = sum(t.state is TrialState.COMPLETE for t in trials)
            if done >= settings.trials:
                return None
            if done + sum(t.state is TrialState.RUNNING for t in trials) < settings.trials:
                seed = int(np.random.SeedSequence([settings.seed, len(trials)]).generate_state(1)[0])
                sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=STARTUP_TRIALS)
                return store.take(optuna.load_study(study_name=settings.study, storage=store.storage,
                                                    sampler=sampler))
        time.sleep(WAIT_S)


def run_worker(settings: TuneSettings, worker: int = 0) -> None:
    """Run trials until the study holds ``settings.trials`` completed ones."""
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    store = open_store(settings.storage, settings.study)
    base = settings.base()
    while (trial := _take_trial(settings, store)) is not None:
        start = time.perf_counter()
        with store.running(trial):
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
