"""The MPF pipeline driving the simulated robot, scored against ground truth."""
import json

import pytest

from mpf.cli import main


def run(tmp_path, scenario: str, variant: str, seconds: float | None = None) -> dict:
    """metrics.json of the episode (the scenario's whole duration unless ``seconds``), with
    timing.json under ``"timing"``."""
    out = tmp_path / f"{scenario}_{variant}"
    limit = ["--seconds", str(seconds)] if seconds is not None else []
    assert main(["run", scenario, "--pipeline", variant, "--out", str(out), "--quiet", *limit]) == 0
    return {**json.loads((out / "metrics.json").read_text()), "timing": json.loads((out / "timing.json").read_text())}


def test_width_grr_follows_the_default_scenario_to_the_end(tmp_path):
    m = run(tmp_path, "default", "WIDTH_GRR")
    assert m["target_correct_ratio"] >= 0.95
    assert m["collisions"] == 0 and m["obstacle_contacts"] == 0
    assert m["mean_follow_distance_error_m"] <= 0.3
    assert m["sim_seconds"] == pytest.approx(36.0)
    assert set(m["timing"]["ms_per_frame"]) == {"detect", "features", "track", "reid", "control"}
    assert "ms_per_frame" not in m


CLOSE_RANGE_SECONDS = 18.0
"""The first 18 of close_range's 32 s (as in the default regression suite): the 4 s wait,
her first walk and stop, and most of the second walk, where height-based tracking loses
her (at 18 s: 5.1 s lost, 0.72 correct; width-based 0.3 s, 0.99. Before the controller
stopped for a target unseen for 0.5 s, the robot drove on blind and height-based tracking
lost her for 7.9 s, 0.56 correct)."""


def test_at_close_range_width_tracking_keeps_the_target_and_height_tracking_loses_it(tmp_path):
    width = run(tmp_path, "close_range", "WIDTH_GRR", CLOSE_RANGE_SECONDS)
    height = run(tmp_path, "close_range", "HEIGHT_CCF", CLOSE_RANGE_SECONDS)
    assert width["target_correct_ratio"] >= 0.8
    assert height["target_correct_ratio"] <= width["target_correct_ratio"] - 0.15
    assert height["target_lost_seconds"] >= width["target_lost_seconds"] + 4.0
    assert width["collisions"] == 0


def test_unknown_variant_and_bad_config_stop_with_exit_code_2(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", "default", "--pipeline", "FAST_GRR", "--out", str(out), "--quiet"]) == 2
    assert "unknown variant 'FAST_GRR'" in capsys.readouterr().err
    bad = tmp_path / "p.yaml"
    bad.write_text("reid: {state_machine: {id_frames: 0}}\n")
    assert main(["run", "default", "--config", str(bad), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert "reid.state_machine.id_frames" in err and len(err.splitlines()) == 1
    assert not out.exists()
