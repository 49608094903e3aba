"""The end of a study: held-out comparison, best config file, summary and history plot."""
from __future__ import annotations

import os
import time
from importlib.resources import files
from pathlib import Path
from typing import Any

import optuna
import yaml
from optuna.trial import TrialState

from mpf.configio import read_yaml
from mpf.logio import write_json_atomic, write_text_atomic
from mpf.variants import load_pipeline_config
from sim.tune.objective import COMPONENTS
from sim.tune.space import apply, nested
from sim.tune.storage import open_store
from sim.tune.study import DEFAULT_VARIANT, TuneSettings, check_settings, evaluate, open_study, run_workers

DEFAULT_PARAMS = files("sim.tune") / "data" / "tune_controller.yaml"


def _merge(base: dict, changes: dict) -> dict:
    out = dict(base)
    for key, value in changes.items():
        out[key] = _merge(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def write_best_config(settings: TuneSettings, params: dict[str, Any], path: Path) -> None:
    """Write the base config file's settings with ``params`` set, as a file that
    ``mpf run --config`` accepts; checks it loads back to the tuned config."""
    base_data = read_yaml(settings.config) if settings.config is not None else None
    data = _merge(base_data or {}, nested(params))
    header = (f"# Best parameters of tuning study {settings.study!r} ({settings.mode} mode, "
              f"scenarios {', '.join(settings.scenarios)}).\n"
              f"# Use: mpf run SCENARIO --pipeline {DEFAULT_VARIANT} --config {path}\n")
    write_text_atomic(path, header + yaml.safe_dump(data, sort_keys=False))
    if load_pipeline_config(DEFAULT_VARIANT, path) != apply(settings.base(), params):
        raise RuntimeError(f"{path} does not load back to the tuned config")


def plot_history(study: optuna.Study, path: Path) -> None:
    """Cost of every completed trial and the best so far, as a PNG."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    trials = [t for t in study.get_trials(deepcopy=False) if t.state is TrialState.COMPLETE]
    numbers = [t.number for t in trials]
    values = [t.value for t in trials]
    best = [min(values[:i + 1]) for i in range(len(values))]
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(numbers, values, "o", ms=4, label="trial cost")
    ax.step(numbers, best, where="post", color="C3", label="best so far")
    ax.set(xlabel="trial", ylabel="cost J (lower is better)", title=f"study {study.study_name}")
    if min(values) > 0:
        ax.set_yscale("log")
    ax.legend()
    fig.tight_layout()
    tmp = path.with_name(path.name + ".tmp.png")
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    os.replace(tmp, path)


def tune(settings: TuneSettings, plot: bool = False) -> dict:
    """Run the study to ``settings.trials`` completed trials, compare the best with the
    base config on held-out seeds, write best.yaml, summary.json (and history.png)."""
    check_settings(settings)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    start = time.perf_counter()
    where = open_store(settings.storage, settings.study).describe()  # a bad URL fails here, first
    study = open_study(settings)
    before = sum(t.state is TrialState.COMPLETE for t in study.get_trials(deepcopy=False))
    run_workers(settings)
    completed = [t for t in study.get_trials(deepcopy=False) if t.state is TrialState.COMPLETE]
    best = study.best_trial
    base = settings.base()
    heldout = settings.heldout_seeds()
    default_eval = evaluate(settings, base, heldout)
    best_eval = evaluate(settings, apply(base, best.params), heldout)
    folder = settings.folder
    write_best_config(settings, best.params, folder / "best.yaml")
    files = {"storage": where, "best_config": str(folder / "best.yaml"),
             "summary": str(folder / "summary.json")}
    if plot:
        plot_history(study, folder / "history.png")
        files["plot"] = str(folder / "history.png")
    base_cost = default_eval["cost"]
    summary = {"study": settings.study, "mode": settings.mode,
               "physics": settings.physics if settings.mode == "state" else None,
               "scenarios": list(settings.scenarios),
               "parameters_file": settings.space.source,
               "base_config": str(settings.config) if settings.config else None,
               "completed_trials": len(completed), "resumed_trials": before,
               "wall_seconds": round(time.perf_counter() - start, 2),
               "best_trial": best.number, "best_tuning_cost": best.value, "best_params": best.params,
               "tuning_seeds": settings.tuning_seeds(), "heldout_seeds": heldout,
               "heldout_default": default_eval, "heldout_best": best_eval,
               "heldout_improvement": (base_cost - best_eval["cost"]) / base_cost if base_cost > 0 else None,
               "files": files}
    write_json_atomic(folder / "summary.json", summary)
    return summary


def print_summary(summary: dict) -> None:
    print(f"study {summary['study']}: {summary['completed_trials']} completed trials "
          f"({summary['resumed_trials']} from before), {summary['wall_seconds']:.1f} s wall")
    print(f"best trial {summary['best_trial']}: tuning cost {summary['best_tuning_cost']:.4f}")
    for path, value in summary["best_params"].items():
        print(f"  {path} = {value:.4g}" if isinstance(value, float) else f"  {path} = {value}")
    seeds = summary["heldout_seeds"]
    old, new = summary["heldout_default"], summary["heldout_best"]
    gain = summary["heldout_improvement"]
    print(f"held-out seeds {seeds[0]}..{seeds[-1]}: cost {old['cost']:.4f} (defaults) -> {new['cost']:.4f} (best)"
          + (f", {100 * gain:.1f} % lower" if gain is not None else ""))
    for name in COMPONENTS:
        print(f"  {name:<20} {old[name]:8.4f} -> {new[name]:8.4f}")
    print("wrote " + ", ".join(summary["files"].values()))
