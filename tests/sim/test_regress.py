"""`mpf regress`: thresholds, file validation, and the committed baseline catching
injected tracker and classifier defects (episodes run in-process with jobs=1)."""
from __future__ import annotations

import argparse
import dataclasses
import json

import numpy as np
import pytest
import yaml

from mpf.configio import ConfigError
from mpf.cli import build_parser
from sim.commands.regress import run as regress_command
from sim.regress import run_suite
from sim.regress.baseline import Threshold, check_episode, load_baseline, updated, write_baseline
from sim.regress.report import table_rows
from sim.regress.suites import Job, load_suite


def parse(*argv: str) -> argparse.Namespace:
    return build_parser().parse_args(["regress", *argv])


def test_threshold_direction_margin_and_missing_values():
    higher = Threshold(0.9, "higher", 0.1)
    lower = Threshold(2.0, "lower", 0.5)
    assert higher.passes(0.8) and not higher.passes(0.79) and not higher.passes(None)
    assert lower.passes(2.5) and not lower.passes(2.51) and not lower.passes(float("nan"))
    job = Job("default", "WIDTH_GRR", 0, None)
    checks = check_episode(job, {"target_correct_ratio": None, "at_fault_collisions": 0},
                           {"target_correct_ratio": higher})
    assert [(c.metric, c.passed) for c in checks] == [("target_correct_ratio", False), ("at_fault_collisions", True)]
    at_fault = check_episode(job, {"target_correct_ratio": 0.95, "at_fault_collisions": 1},
                             {"target_correct_ratio": higher})
    assert [c.passed for c in at_fault] == [True, False]  # a fixed threshold: no baseline entry
    unbaselined = check_episode(job, {"collisions": 0}, None)
    assert not any(c.passed for c in unbaselined) and "no baseline entry" in unbaselined[0].describe()


def test_update_keeps_margins_takes_worst_seed_and_round_trips(tmp_path):
    jobs = [Job("default", "oracle", s, 5.0) for s in (0, 1)]
    runs = [{"collisions": 0, "min_person_distance_m": 1.2, "mean_follow_distance_error_m": 0.1},
            {"collisions": 1, "min_person_distance_m": 0.9, "mean_follow_distance_error_m": 0.3}]
    previous = {("default", "oracle"): {"collisions": Threshold(0, "lower", 2.0)}}
    new = updated(previous, list(zip(jobs, runs)))[("default", "oracle")]
    assert new["collisions"] == Threshold(1, "lower", 2.0)
    assert new["min_person_distance_m"].value == 0.9 and new["min_person_distance_m"].better == "higher"
    assert new["mean_follow_distance_error_m"].value == 0.3
    path = tmp_path / "baseline.yaml"
    write_baseline({"ci": {("default", "oracle"): new}}, path)
    assert load_baseline(path) == {"ci": {("default", "oracle"): new}}


@pytest.mark.parametrize("entry, field", [
    ({"collisions": {"value": 0, "better": "lower", "margin": -1}}, "metrics.collisions.margin"),
    ({"collisions": {"value": 0, "better": "up", "margin": 0}}, "metrics.collisions.better"),
    ({"target_correct_ratio": {"value": 1, "better": "higher", "margin": 0}}, "metrics.target_correct_ratio"),
])
def test_bad_baseline_file_names_the_field(tmp_path, entry, field):
    path = tmp_path / "baseline.yaml"
    path.write_text(yaml.safe_dump({"suites": {"s": [{"scenario": "default", "variant": "oracle",
                                                      "metrics": entry}]}}))
    with pytest.raises(ConfigError, match=f"suites.s\\[0\\].{field}"):
        load_baseline(path)


@pytest.mark.parametrize("episode, field", [
    ({"scenario": "default", "variant": "NOPE", "seeds": [0]}, "episodes[0]: --pipeline: unknown variant"),
    ({"scenario": "default", "variant": "oracle", "seeds": []}, "episodes[0].seeds: is empty"),
    ({"scenario": "default", "variant": "oracle", "seeds": [0], "seconds": "x"}, "episodes[0].seconds"),
    ({"scenario": "default", "variant": "oracle"}, "episodes[0].seeds: missing"),
])
def test_bad_suite_file_names_the_field(tmp_path, episode, field):
    path = tmp_path / "suites.yaml"
    path.write_text(yaml.safe_dump({"suites": {"s": {"episodes": [episode]}}}))
    with pytest.raises(ConfigError, match="suites.s." + field.replace("[", "\\[").replace("]", "\\]")):
        load_suite("s", path)


def test_committed_suites_are_valid():
    assert load_suite("smoke").episodes and load_suite("default").episodes
    assert set(load_baseline()) >= {"smoke", "default"}


def test_smoke_passes_the_committed_baseline(tmp_path, capsys):
    assert regress_command(parse("--suite", "smoke", "--jobs", "1", "--out", str(tmp_path), "--quiet")) == 0
    assert "PASS" in capsys.readouterr().out
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["passed"] and report["episodes"][0]["checks"]
    assert "| default | WIDTH_GRR | 0 |" in (tmp_path / "report.md").read_text()


def failing_lines(tmp_path, capsys) -> list[str]:
    code = regress_command(parse("--suite", "smoke", "--jobs", "1", "--out", str(tmp_path), "--quiet"))
    out = capsys.readouterr().out
    assert code == 1 and "FAIL" in out
    assert json.loads((tmp_path / "report.json").read_text())["passed"] is False
    return [line for line in out.splitlines() if line.startswith("  default WIDTH_GRR seed 0: ")]


def test_random_classifier_scores_fail_the_smoke_suite(tmp_path, capsys, monkeypatch):
    rng = np.random.default_rng(0)
    monkeypatch.setattr("mpf.reid.ridge.RidgeRegressor.predict", lambda self, x: rng.uniform(0, 1, len(x)))
    lines = failing_lines(tmp_path, capsys)
    assert any("target_correct_ratio = " in line and "threshold >= " in line for line in lines), lines


def test_offset_tracker_measurements_fail_the_smoke_suite(tmp_path, capsys, monkeypatch):
    import mpf.tracker.width_model as width_model

    honest = width_model.measure_box

    def offset(*args, **kwargs):
        m = honest(*args, **kwargs)
        return dataclasses.replace(m, position=m.position + np.array([1.0, 0.0]))

    monkeypatch.setattr(width_model, "measure_box", offset)
    lines = failing_lines(tmp_path, capsys)
    assert any("mean_follow_distance_error_m = " in line and "threshold <= " in line for line in lines), lines


def test_an_episode_that_raises_in_a_worker_fails_alone_and_the_report_is_written(tmp_path):
    suites, baseline = tmp_path / "suites.yaml", tmp_path / "baseline.yaml"
    suites.write_text(yaml.safe_dump({"suites": {"s": {"episodes": [
        {"scenario": "default", "variant": "oracle", "seeds": [0, 1], "seconds": 0.5}]}}}))
    loose = {"value": 0, "better": "lower", "margin": 100}
    baseline.write_text(yaml.safe_dump({"suites": {"s": [{"scenario": "default", "variant": "oracle",
                                                          "metrics": {"collisions": loose}}]}}))
    out = tmp_path / "out"
    (out / "episodes").mkdir(parents=True)
    (out / "episodes" / "default_oracle_s1").write_text("a file where the episode folder goes")
    run = run_suite("s", out, jobs=2, baseline_file=baseline, suites_file=suites, progress=False)
    first, second = run.results
    assert first.passed and first.outcome.metrics["sim_seconds"] == pytest.approx(0.5, abs=0.1)
    assert not second.passed and second.outcome.metrics is None
    assert second.outcome.error.startswith("FileExistsError: ") and "\n" not in second.outcome.error
    assert run.failures() == [f"default oracle seed 1: episode failed: {second.outcome.error}"]
    report = json.loads((out / "report.json").read_text())
    assert [e["passed"] for e in report["episodes"]] == [True, False]
    header, ok, failed = table_rows(run.results)
    assert float(ok[header.index("wall_s")]) > 0 and failed[header.index("wall_s")] == "-"  # from timing.json
    assert "wall_seconds" not in report["episodes"][0]["metrics"] and report["episodes"][0]["timing"]["wall_seconds"] > 0
    assert "episode failed: FileExistsError" in (out / "report.md").read_text()


def test_bad_arguments_raise_before_anything_runs(tmp_path):
    with pytest.raises(ConfigError, match="no suite 'nope'"):
        regress_command(parse("--suite", "nope", "--out", str(tmp_path / "o")))
    with pytest.raises(ConfigError, match="--jobs"):
        regress_command(parse("--jobs", "0", "--out", str(tmp_path / "o")))
    assert not (tmp_path / "o").exists()


def test_update_baseline_writes_the_checkout_copy_and_refuses_an_installed_one(tmp_path, monkeypatch):
    import sim.regress.baseline as baseline_module

    baseline_module.check_writable(baseline_module.BASELINE_FILE)  # this checkout: rewritable
    installed = tmp_path / "site-packages"
    monkeypatch.setattr(baseline_module, "_installed_dirs", lambda: {installed})
    with pytest.raises(ConfigError, match=r"--update-baseline: .* inside the installed package; give --baseline FILE"):
        run_suite("smoke", tmp_path / "o", jobs=1, baseline_file=installed / "sim/regress/data/baseline.yaml",
                  update_baseline=True)
    assert not (tmp_path / "o").exists()
