"""`mpf run`: outputs, determinism, bad scenarios, and a run killed mid-way."""
import csv
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

from mpf.cli import main
from sim.humans.motion import CORNER_CUT
from sim.kinematic import KinematicWorld
from sim.observers import groundtruth_columns
from sim.plot import SIZE_PX
from sim.scenario import (PERSON_CLEARANCE, SCENES_DIR, arc_cut, builtin_names, corner_cuts, load_scenario,
                          resolve_scenario, tight_corners)
from tests.sim import scenes


def run(args) -> int:
    return main(["run", *map(str, args), "--quiet"])


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_run_writes_metrics_groundtruth_and_video(tmp_path, capsys):
    out = tmp_path / "out"
    assert run(["default", "--out", out, "--seconds", 2, "--video"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    for key in ("scenario", "seed", "sim_seconds", "frames", "collisions", "min_person_distance_m",
                "mean_follow_distance_error_m"):
        assert key in metrics
    timing = json.loads((out / "timing.json").read_text())  # the wall clock stays out of metrics.json
    assert set(timing) == {"wall_seconds", "real_time_factor", "sim_ms_per_frame"} and not set(timing) & set(metrics)
    assert timing["real_time_factor"] == pytest.approx(metrics["sim_seconds"] / timing["wall_seconds"], rel=0.01)
    assert metrics["sim_seconds"] == pytest.approx(2.0) and metrics["frames"] == 31
    rows = read_rows(out / "groundtruth.csv")
    assert len(rows) == metrics["frames"]
    assert list(rows[0]) == groundtruth_columns(["alice", "bob", "carol"])
    assert rows[0]["alice.u_tl"] != "" and rows[0]["bob.u_tl"] == ""  # bob waits out of view
    assert 0.0 < float(rows[0]["alice.visible_fraction"]) <= 1.0
    assert (out / "video.mp4").stat().st_size > 10_000
    assert sorted(p.name for p in out.iterdir()) == ["groundtruth.csv", "metrics.json", "plot.png", "timing.json",
                                                     "video.mp4"]
    assert png_size(out / "plot.png") == SIZE_PX  # the oracle's: map and distance, no pipeline rows
    printed = capsys.readouterr().out
    assert "mean_follow_distance_error_m" in printed and "real_time_factor" in printed
    assert f"{out}/timing.json" in printed


def png_size(path) -> tuple[int, int]:
    """(width, height) px from a PNG's IHDR chunk; fails if the file is not a PNG."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_a_pipeline_run_plots_its_estimates_and_choices(tmp_path, capsys):
    out = tmp_path / "out"
    assert run(["default", "--out", out, "--seconds", 1.5, "--pipeline", "WIDTH_GRR"]) == 0
    assert png_size(out / "plot.png") == SIZE_PX
    assert f"{out}/plot.png" in capsys.readouterr().out
    assert not list(out.glob("*.tmp"))


def test_a_pipeline_run_that_never_gets_a_frame_still_plots(tmp_path):
    """The camera's latency outlasts the run: frames.csv holds its header alone."""
    scene = scenes.write(tmp_path, scenes.scenario([scenes.person("p", 2.0, 0.0)], duration=0.5,
                                                   camera={"latency": 1.0}))
    out = tmp_path / "out"
    assert run([scene, "--out", out, "--pipeline", "WIDTH_GRR"]) == 0
    assert len(read_rows(out / "frames.csv")) == 0 and len(read_rows(out / "groundtruth.csv")) == 8
    assert png_size(out / "plot.png") == SIZE_PX


def test_a_blackout_after_the_end_of_a_shortened_run_is_not_scored(tmp_path):
    """Cut short by --seconds before its burst, the run saw no blackout: none to stop for."""
    scene = scenes.write(tmp_path, scenes.scenario([scenes.person("p", 2.0, 0.0)], duration=5.0,
                                                   faults={"blackouts": [{"at": 3.0, "duration": 1.0}]}))
    out = tmp_path / "out"
    assert run([scene, "--out", out, "--seconds", 1.0]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["blackouts"] == 0 and metrics["blackout_stop_latency_s"] is None


def test_a_second_run_into_the_same_folder_needs_overwrite(tmp_path, capsys):
    out = tmp_path / "out"
    assert run(["default", "--out", out, "--seconds", 0.5]) == 0
    before = (out / "groundtruth.csv").read_bytes()
    assert run(["default", "--out", out, "--seconds", 0.5]) == 2
    assert "holds a previous run" in capsys.readouterr().err
    assert (out / "groundtruth.csv").read_bytes() == before
    assert run(["default", "--out", out, "--seconds", 0.5, "--overwrite"]) == 0


def test_same_seed_same_log_other_seed_differs_only_where_random(tmp_path):
    logs = {}
    for label, seed in (("a", 3), ("b", 3), ("c", 4)):
        out = tmp_path / label
        assert run(["room_lookalike", "--out", out, "--seconds", 3, "--seed", seed]) == 0
        logs[label] = (out / "groundtruth.csv").read_bytes()
    assert logs["a"] == logs["b"]
    a = read_rows(tmp_path / "a" / "groundtruth.csv")
    c = read_rows(tmp_path / "c" / "groundtruth.csv")
    assert a[0]["alice.x"] != c[0]["alice.x"]  # alice's start is declared random
    assert [r["twin.x"] for r in a] == [r["twin.x"] for r in c]  # the twin's motion is not


def _default_scene() -> dict:
    return yaml.safe_load((SCENES_DIR / "default.yaml").read_text())


def _mutations():
    def edit(fn):
        data = _default_scene()
        fn(data)
        return data
    return [
        ("unknown field", edit(lambda d: d.update(speed=3)), "speed: unknown field"),
        ("wrong type", edit(lambda d: d.update(duration="long")), "duration: 'long' is not allowed"),
        ("out of range", edit(lambda d: d["follow"].update(distance=50.0)), "follow.distance: 50.0 is out of range"),
        ("negative duration", edit(lambda d: d.update(duration=-5)), "duration: -5.0 is out of range"),
        ("unknown arena", edit(lambda d: d["arena"].update(type="castle")), "arena.type: 'castle' is not allowed"),
        ("unknown target", edit(lambda d: d["follow"].update(target="zed")), "follow.target: 'zed' is not a person"),
        ("unknown like", edit(lambda d: d["people"][1].update(like="zed")), "people[1].like: 'zed' is not a person"),
        ("waypoint in a wall", edit(lambda d: d["people"][0]["path"].insert(1, {"to": [5.3, 2.75]})),
         "people[0].path[1].to: [5.30, 2.75] is inside arena/corridor_left_passage0_wall_a (or within 0.25 m of it)"),
        ("waypoint off the floor", edit(lambda d: d["people"][0]["path"].insert(1, {"to": [3.0, 2.0]})),
         "people[0].path[1].to: [3.00, 2.00] is off the arena's floor (beyond its walls or within 0.25 m of them)"),
        ("walk through a pillar", edit(lambda d: d["people"][0]["path"].insert(1, {"to": [6.0, -0.8]})),
         "goes through arena/pillar_0"),
        ("duplicate name", edit(lambda d: d["people"][2].update(name="alice")), "people[2].name: 'alice' is used twice"),
        ("unknown colour", edit(lambda d: d["people"][0]["appearance"].update(top="plaid")), "unknown colour 'plaid'"),
        ("bad resolution", edit(lambda d: d["camera"].update(resolution=[640, 480])), "resolution 640x480 is not allowed"),
        ("inverted range", edit(lambda d: d["people"][2].update(speed_scale={"uniform": [1.2, 0.8]})),
         "people[2].speed_scale: range [1.2, 0.8] is inverted"),
        ("unknown step", edit(lambda d: d["people"][0]["path"].insert(0, {"fly": 3})), "people[0].path[0]: mapping with keys ['fly']"),
        ("look-alike cycle", edit(lambda d: d["people"][0].update(like="bob")), "makes a cycle of look-alikes"),
        ("fps", edit(lambda d: d["camera"].update(fps=25)), "camera.fps: 25 is not allowed; expected one of 6, 15, 30"),
    ]


def test_a_corner_round_a_door_jamb_is_cut_less_and_keeps_clear_of_it(tmp_path):
    """A turn into a side doorway whose legs pass 0.26 m from the jamb: rounded by the full
    CORNER_CUT her body would clip it, so her cut there shrinks and her path keeps clear."""
    data = _default_scene()
    data["people"][1].update(start=dict(x=8.0, y=0.99, yaw=3.1416),
                             path=[{"to": [6.34, 0.99], "speed": 1.2}, {"to": [6.34, 3.0], "speed": 1.2}])
    scenario, source = load_scenario(str(scenes.write(tmp_path, data, "jamb.yaml")))
    resolved = resolve_scenario(scenario, 0)
    world = KinematicWorld(resolved, source, 0)
    cuts = corner_cuts(resolved, world.layout)
    assert 0.0 < cuts[1][0] < CORNER_CUT and cuts[0] == (CORNER_CUT,) * len(resolved.people[0].path)
    path = [world.crowd.scripts[1].advance(0.02 * k, (-50.0, 0.0)) for k in range(1, 400)]
    assert not any(world.layout.contains_obstacle(np.array([s.x, s.y]), PERSON_CLEARANCE - 0.01) for s in path)
    assert (path[-1].x, path[-1].y) == pytest.approx((6.34, 3.0), abs=1e-3)


def test_corners_passed_as_open_round_at_the_full_cut_at_any_speed():
    """tight_corners leaves out the corners it proves clear at every speed: the full arc
    check agrees on every built-in scene, from a slow walk to a run, and the door-jamb
    corner above stays in."""
    checked = 0
    for name in builtin_names():
        scenario, source = load_scenario(name)
        resolved = resolve_scenario(scenario, 0)
        layout = KinematicWorld(resolved, source, 0).layout
        for person in resolved.people:
            here = (person.start.x, person.start.y)
            tight = tight_corners(person.start, person.path, person.loop, layout)
            for j, step in enumerate(person.path):
                following = person.path[(j + 1) % len(person.path)]
                if tight[j] is None and hasattr(step, "to") and hasattr(following, "to") and (
                        person.loop or j + 1 < len(person.path)):
                    checked += 1
                    assert all(arc_cut(here, step.to, following.to, speed, layout) == CORNER_CUT
                               for speed in (0.3, 1.0, 1.8, 3.0)), (name, person.name, j)
                here = getattr(step, "to", here)
    assert checked >= 40  # 50 corners of the 17 scenes at this commit


@pytest.mark.parametrize("label, data, message", _mutations(), ids=[m[0] for m in _mutations()])
def test_malformed_scenario_gives_one_line_error_and_writes_nothing(tmp_path, capsys, label, data, message):
    path = scenes.write(tmp_path, data, "bad.yaml")
    out = tmp_path / "out"
    assert run([path, "--out", out]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert str(path) in err and message in err, err
    assert not out.exists()


@pytest.mark.parametrize("text, message", [
    ("", "expected a mapping at the top level"),
    ("people: [\n", "invalid YAML at line 2"),
    ("!!python/object/apply:os.system ['touch /tmp/pwned']\n", "invalid YAML"),
])
def test_unparseable_scenario_files_are_rejected(tmp_path, capsys, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    assert run([path, "--out", tmp_path / "out"]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_unknown_scenario_name_lists_the_builtin_ones(tmp_path, capsys):
    assert run(["nosuchscene", "--out", tmp_path / "out"]) == 2
    err = capsys.readouterr().err
    from sim.scenario import builtin_names
    assert "unknown scenario 'nosuchscene'; built-in: " + ", ".join(builtin_names()) in err
    assert "room_lookalike" in err and "\n" not in err.strip()


def test_a_killed_run_leaves_a_readable_groundtruth_log(tmp_path):
    out = tmp_path / "out"
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    proc = subprocess.Popen([sys.executable, "-m", "mpf", "run", "default", "--out", str(out), "--quiet"],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    log = out / "groundtruth.csv"
    deadline = time.time() + 60
    while time.time() < deadline and (not log.exists() or log.stat().st_size < 20_000):
        time.sleep(0.2)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    rows = read_rows(log)
    assert len(rows) > 20
    assert all(len(r) == len(rows[0]) and None not in r.values() for r in rows)
    assert [int(r["frame"]) for r in rows] == list(range(len(rows)))
    assert not (out / "metrics.json").exists()
