"""mpf tune: range-file validation, the cost formula, and short state-mode studies that
improve on bad gains, resume after an interruption and replace a killed run's trial."""
from __future__ import annotations

import socket

import numpy as np
import optuna
import pytest
import yaml
from optuna.trial import TrialState

from mpf.backends.ros.config import RobotNodeConfig
from mpf.cli import EXIT_BAD_INPUT, main
from mpf.configio import ConfigError
from mpf.variants import load_pipeline_config
from sim.tune.objective import EpisodeTrace, ObjectiveWeights, components, cost
from sim.tune.report import DEFAULT_PARAMS, tune
from sim.tune.space import load_space
from sim.tune.study import TuneSettings, baseline_values, open_study
from tests.sim import scenes

RANGES = {"parameters": {"controller.distance_pid.kp": {"low": 0.1, "high": 3.0},
                         "controller.heading_pid.kp": {"low": 0.3, "high": 4.0},
                         "controller.feedforward": {"low": 0.0, "high": 1.5}},
          "state_noise": {"position_std": 0.05, "velocity_std": 0.1}}
BAD_GAINS = {"controller": {"distance_pid": {"kp": 0.1, "ki": 0.0, "kd": 0.0},
                            "heading_pid": {"kp": 0.3}, "feedforward": 0.0}}
"""Inside RANGES, so the study's first trial is exactly these gains."""
INT_PATH = "width_tracker.lifecycle.confirm_after"


def _write(tmp_path, name, data):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture
def settings(tmp_path):
    """A 7 s open-arena scene: the target walks away at 0.7 m/s, a bystander stands by."""
    scene = scenes.write(tmp_path, scenes.scenario(
        [scenes.person("tina", 2.0, 0.0, body="cylinder", path=[{"to": [8.0, 0.5], "speed": 0.7}]),
         scenes.person("bo", 3.0, -1.8, body="cylinder")], duration=7.0))

    def make(trials, seeds=1):
        return TuneSettings(study="walk", scenarios=(str(scene),), trials=trials,
                            space=load_space(_write(tmp_path, "ranges.yaml", RANGES)),
                            config=_write(tmp_path, "bad.yaml", BAD_GAINS), storage=tmp_path / "tune",
                            seeds=seeds, holdout_seeds=1)
    return make


def _journal(s: TuneSettings) -> optuna.Study:
    storage = optuna.storages.JournalStorage(
        optuna.storages.journal.JournalFileBackend(str(s.folder / "journal.log")))
    return optuna.load_study(study_name=s.study, storage=storage)


def test_interrupted_study_resumes_and_beats_bad_gains_on_heldout_seeds(settings):
    first = tune(settings(2))
    before = [(t.number, t.params, t.value) for t in _journal(settings(2)).trials]
    summary = tune(settings(4), plot=True)
    trials = _journal(settings(4)).trials
    assert [(t.number, t.params, t.value) for t in trials[:2]] == before
    assert [t.state for t in trials] == [TrialState.COMPLETE] * 4
    assert (first["completed_trials"], summary["completed_trials"], summary["resumed_trials"]) == (2, 4, 2)
    assert trials[0].params == {"controller.distance_pid.kp": 0.1, "controller.heading_pid.kp": 0.3,
                                "controller.feedforward": 0.0}
    assert summary["heldout_seeds"] == [1000]
    assert summary["heldout_best"]["cost"] < 0.8 * summary["heldout_default"]["cost"]
    assert summary["heldout_improvement"] > 0.2
    best = load_pipeline_config("WIDTH_GRR", summary["files"]["best_config"])
    assert best.controller.distance_pid.kp == pytest.approx(summary["best_params"]["controller.distance_pid.kp"])
    assert best.controller.distance_pid.ki == 0.0  # the base config's untuned values are kept
    assert (settings(4).folder / "history.png").read_bytes()[:4] == b"\x89PNG"


def test_killed_runs_trial_is_replaced_and_the_baseline_requeued(settings):
    s = settings(1)
    study = open_study(s)
    killed = study.ask()  # the enqueued baseline, left running by a "dead" process
    killed.set_user_attr("process", f"{socket.gethostname()}:1:0")
    summary = tune(s)
    trials = _journal(s).trials
    assert [t.state for t in trials] == [TrialState.FAIL, TrialState.COMPLETE]
    assert trials[1].params == {"controller.distance_pid.kp": 0.1, "controller.heading_pid.kp": 0.3,
                                "controller.feedforward": 0.0}
    assert summary["completed_trials"] == 1


def test_resuming_with_other_settings_is_refused(settings):
    open_study(settings(1))
    with pytest.raises(ConfigError, match="other settings \\(seeds\\)"):
        open_study(settings(1, seeds=2))


def test_a_fresh_study_of_the_default_ranges_starts_from_the_default_config(tmp_path):
    """Its first trial is the base config: every default range holds the value it runs with,
    and a controller limit left null stands for the robot's."""
    space = load_space(DEFAULT_PARAMS)
    base = load_pipeline_config("WIDTH_GRR")
    assert base.controller.max_acc_v is None
    values = baseline_values(base, [p.path for p in space.params])
    assert values["controller.max_acc_v"] == RobotNodeConfig().safety.max_acc_v
    assert all(p.contains(values[p.path]) for p in space.params)
    study = open_study(TuneSettings(study="fresh", scenarios=("default",), trials=1, space=space,
                                    storage=tmp_path / "tune"))
    first = study.get_trials(states=(TrialState.WAITING,))[0]
    assert first.user_attrs == {"baseline": True} and set(first.system_attrs["fixed_params"]) == set(values)


def test_episode_cost_formula():
    trace = EpisodeTrace(1.5, dt=np.array([0.5, 0.5, 1.0]), distance=np.array([1.5, 2.5, 1.0]),
                         v=np.array([0.0, 0.5, 0.5]), w=np.array([0.0, 0.0, -1.0]),
                         lost_s=0.5, wrong_s=0.0, contacts=1)
    parts = components(trace, ObjectiveWeights())
    assert parts == pytest.approx({"distance_error_m": 0.5, "outside_band_share": 0.25, "lost_share": 0.25,
                                   "wrong_person_share": 0.0, "smoothness": 1.0, "contacts": 1.0})
    assert cost(parts, ObjectiveWeights()) == pytest.approx(0.5 + 0.25 + 0.25 + 0.1 + 100.0)


def test_default_range_file_is_valid():
    space = load_space(DEFAULT_PARAMS)
    assert "controller.distance_pid.kp" in [p.path for p in space.params]
    assert space.state_noise.hide_out_of_view


@pytest.mark.parametrize("entry, message", [
    ({"controller.distance_pid.kq": {"low": 0, "high": 1}}, "unknown parameter: controller.distance_pid has no field 'kq'"),
    ({"controler.feedforward": {"low": 0, "high": 1}}, "unknown parameter: the pipeline config has no field"),
    ({"controller.feedforward": {"low": 1.0, "high": 0.5}}, "range [1.0, 0.5] is inverted"),
    ({"controller.feedforward": {"low": 0.5, "high": 0.5}}, "range [0.5, 0.5] is empty"),
    ({"controller.feedforward": {"low": "a", "high": 1.0}}, "low 'a' is not allowed; expected a number"),
    ({"controller.feedforward": {"low": 0.0, "high": 2.0}}, "high 2.0 is out of range; allowed [0.0, 1.5]"),
    ({"controller.reverse": {"low": 0, "high": 1}}, "takes no numeric range; give {choices: [...]}"),
    ({"controller.lost_policy": {"choices": ["stop", "spin"]}}, "choice 'spin' is not allowed"),
    ({"controller.distance": {"low": 1.0, "high": 2.0}}, "cannot be tuned"),
    ({"controller.distance_pid": {"low": 0, "high": 1}}, "is not a scalar field"),
])
def test_bad_range_files_give_one_line_errors(tmp_path, entry, message):
    path = _write(tmp_path, "ranges.yaml", {"parameters": entry})
    with pytest.raises(ConfigError) as info:
        load_space(path)
    text = str(info.value)
    assert "\n" not in text and text.startswith(f"{path}: parameters.{next(iter(entry))}: ")
    assert message in text


def test_int_parameter_needs_integer_bounds(tmp_path):
    good = _write(tmp_path, "good.yaml", {"parameters": {INT_PATH: {"low": 2, "high": 5},
                                                         "controller.reverse": {"choices": [True, False]}}})
    assert {p.path: p.kind for p in load_space(good).params} == {INT_PATH: "int", "controller.reverse": "categorical"}
    bad = _write(tmp_path, "bad.yaml", {"parameters": {INT_PATH: {"low": 2.5, "high": 5}}})
    with pytest.raises(ConfigError, match="low 2.5 is not allowed; expected an integer"):
        load_space(bad)


def test_cli_reports_a_bad_range_file_in_one_line(tmp_path, capsys):
    path = _write(tmp_path, "ranges.yaml", {"parameters": {"controller.feedforward": {"low": 1, "high": 0}}})
    code = main(["tune", "--study", "x", "--scenarios", "default", "--trials", "1", "--params", str(path),
                 "--storage", str(tmp_path / "tune")])
    err = capsys.readouterr().err.strip()
    assert code == EXIT_BAD_INPUT and "\n" not in err
    assert err == f"mpf tune: error: {path}: parameters.controller.feedforward: range [1, 0] is inverted; need low < high"
    assert not (tmp_path / "tune").exists()
