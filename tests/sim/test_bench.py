"""`mpf bench`: both benchmarks in one run, each loop's time per frame against the RGB render."""
import json

from mpf.cli import main
from tests.sim import scenes


def test_bench_without_argument_runs_both_and_writes_the_ratios(tmp_path, capsys):
    out = tmp_path / "bench.json"
    # one walking cylinder at 320x180: each of the six pinned children builds and renders
    # it in a fraction of the default scenario's time (the test checks how the figures relate, not their size)
    scene = scenes.write(tmp_path, scenes.scenario(
        [scenes.person("p", 2.5, 0.0, body="cylinder", path=[{"to": [6.0, 0.0], "speed": 0.8}])],
        camera={"resolution": [320, 180]}))
    assert main(["bench", "--scenario", str(scene), "--seconds", "0.5", "--json", str(out)]) == 0
    figures = json.loads(out.read_text())
    assert set(figures) == {"sim", "pipeline"}
    sim, pipeline = figures["sim"], figures["pipeline"]
    assert sim["rgb_render_ms"] > 0 and pipeline["rgb_render_ms"] > 0 and sim["rgb_render_ms_2_cores"] > 0
    # each loop against the floor on its own cores
    assert sim["oracle_1_core"]["rgb_floor_ms"] == sim["rgb_render_ms"]
    assert pipeline["loop_1_core"]["rgb_floor_ms"] == pipeline["rgb_render_ms"]
    assert sim["oracle_2_cores"]["rgb_floor_ms"] == sim["rgb_render_ms_2_cores"]
    loops = [(sim["oracle_1_core"], sim), (sim["oracle_2_cores"], sim), (pipeline["loop_1_core"], pipeline)]
    for loop, run in loops:
        assert loop["x_rgb"] > 1.0  # a loop renders at least the RGB frame
        assert abs(loop["ms_per_frame"] / loop["rgb_floor_ms"] - loop["x_rgb"]) < 0.01
        assert loop["x_rgb_in_loop"] > 1.0 and abs(loop["ms_per_frame"] / loop["rgb_in_loop_ms"] - loop["x_rgb_in_loop"]) < 0.01
    assert set(pipeline["stage_ms_median"]) == {"detect", "features", "track", "reid", "control"}
    assert "x the RGB render" in capsys.readouterr().out


def test_bench_rejects_a_non_positive_duration(capsys):
    assert main(["bench", "sim", "--seconds", "0"]) == 2
    assert "--seconds: 0.0 must be > 0" in capsys.readouterr().err
