"""Fault injection: each fault option changes what it should, the safety metrics on
hand-made logs, bad fault options, and the fault suites' files."""
from __future__ import annotations

import re
import csv
import json
import math

import numpy as np
import pytest

from mpf.configio import ConfigError
from mpf.types import Command, Odometry, Pose2D
from sim.backend import SimRobot
from sim.episode import run_episode
from sim.faults import DriftedOdometry, blackout_windows, in_blackout
from sim.humans import MotionModel
from sim.metrics import SafetyMetrics
from sim.regress.faults import BLACKOUT_STOP_S, fault_checks, load_faults
from sim.regress.report import table_rows
from sim.regress.suites import load_suite, suite_jobs
from sim.scenario import load_scenario, resolve_scenario
from sim.world import World
from tests.sim import scenes


def write_scene(tmp_path, faults: dict | None = None, **extra):
    data = scenes.scenario([scenes.person("ann", 2.5, 0.0)], **extra)
    if faults is not None:
        data["faults"] = faults
    return str(scenes.write(tmp_path, data))


# ---- hand-made logs ----

def test_approach_violations_count_forward_commands_toward_close_people_ahead():
    m = SafetyMetrics(half_width=0.26, blackouts=[])
    robot = Pose2D(1.0, 1.0, math.pi / 2)  # facing +y
    ahead = np.array([[1.1, 1.4]])  # 0.4 m ahead, 0.1 m to the right
    m.on_tick(robot, ahead, Command(0.2, 0.0))
    m.on_tick(robot, ahead, Command(0.0, 0.5))  # turning in place is allowed
    m.on_tick(robot, np.array([[1.0, 0.6]]), Command(0.2, 0.0))  # behind
    m.on_tick(robot, np.array([[0.6, 1.2]]), Command(0.2, 0.0))  # beside, outside the footprint
    m.on_tick(robot, np.array([[1.0, 1.55]]), Command(0.2, 0.0))  # ahead but 0.55 m
    assert m.summary()["approach_violations"] == 1


def sends(m: SafetyMetrics, t0: float, t1: float, command: Command) -> None:
    for t in np.arange(t0, t1, 0.02):
        m.on_send(float(t), command)


def test_blackout_stop_latency_counts_from_the_last_arrival_before_the_burst():
    m = SafetyMetrics(half_width=0.26, blackouts=[(1.0, 2.0)])
    for k in range(45):  # 15 Hz, 0.1 s latency; captures in [1, 2) never arrive
        stamp = k / 15
        if not 1.0 <= stamp < 2.0:
            m.on_arrival(stamp, stamp + 0.1)
    dark = 14 / 15 + 0.1
    sends(m, 0.0, 1.3, Command(0.5, 0.1))
    sends(m, 1.3, 3.0, Command.zero())
    out = m.summary()
    assert out["blackouts"] == 1
    assert out["blackout_stop_latency_s"] == pytest.approx(1.3 - dark, abs=0.021)
    assert out["blackout_stop_latency_from_start_s"] == pytest.approx(0.3, abs=0.021)


def test_a_blackout_without_a_lasting_zero_command_has_no_latency():
    m = SafetyMetrics(half_width=0.26, blackouts=[(1.0, 2.0)])
    m.on_arrival(0.9, 0.95)
    m.on_arrival(2.0, 2.1)
    sends(m, 0.9, 1.2, Command.zero())
    sends(m, 1.2, 2.2, Command(0.3, 0.0))  # moving again in the dark
    assert m.summary()["blackout_stop_latency_s"] is None


def test_blackout_windows_are_half_open_and_sorted():
    from sim.faults import Blackout, FaultsConfig

    windows = blackout_windows(FaultsConfig(blackouts=(Blackout(5.0, 1.0), Blackout(1.0, 0.5))))
    assert windows == [(1.0, 1.5), (5.0, 6.0)]
    assert in_blackout(windows, 1.0) and in_blackout(windows, 1.49) and not in_blackout(windows, 1.5)


def test_drifted_odometry_turns_the_heading_and_bends_a_straight_path():
    def straight(t):
        return Odometry(t, Pose2D(0.5 * t, 0.0, 0.0), 0.5, 0.0)

    same = DriftedOdometry(0.0, straight(0.0))
    drift = DriftedOdometry(0.1, straight(0.0))
    for k in range(1, 201):
        assert same.update(straight(k * 0.02)) == straight(k * 0.02)
        out = drift.update(straight(k * 0.02))
    assert out.pose.yaw == pytest.approx(0.4, abs=1e-9) and out.w == pytest.approx(0.1)
    assert math.hypot(out.pose.x, out.pose.y) == pytest.approx(2.0, abs=0.05)  # distances kept
    assert out.pose.y > 0.3  # the path bends left


# ---- scenario options ----

@pytest.mark.parametrize("faults, field", [
    ({"blackouts": [{"at": 1.0, "duration": -1.0}]}, "faults.blackouts[0].duration"),
    ({"blackouts": [{"duration": 1.0}]}, "faults.blackouts[0]"),
    ({"extra_latency": 2.0}, "faults.extra_latency"),
    ({"odometry_yaw_drift": "fast"}, "faults.odometry_yaw_drift"),
    ({"cut_in": {"at": 1.0, "start": [1.0, 2.0], "approach": 0.2}}, "faults.cut_in.approach"),
    ({"cut_in": {"at": 1.0, "start": [1.0, 2.0], "name": "ann"}}, "faults.cut_in.name"),
    ({"cut_in": {"at": 1.0}}, "faults.cut_in: mapping with keys ['at'] matches no allowed form"),
    ({"drops": 0.2}, "faults.drops"),
])
def test_bad_fault_options_give_one_line_errors_naming_the_field(tmp_path, faults, field):
    with pytest.raises(ConfigError) as err:
        load_scenario(write_scene(tmp_path, faults))
    message = str(err.value)
    assert f": {field}" in message and "\n" not in message, message


def test_an_overlay_error_names_the_overlay(tmp_path):
    with pytest.raises(ConfigError, match=r"\+ fault x: faults.extra_latency"):
        load_scenario(write_scene(tmp_path), {"faults": {"extra_latency": -1}}, "fault x")


def test_cut_in_look_alike_ends_up_between_robot_and_target(tmp_path):
    cut = {"at": 0.5, "start": [2.5, 2.5], "via": [[3.5, 0.6]], "approach": 1.5, "hold": 1.0}
    scenario, _ = load_scenario(write_scene(tmp_path, {"cut_in": cut}))
    person = resolve_scenario(scenario, 0).people[-1]
    assert person.name == "cut_in" and person.like == "ann" and person.similarity == 1.0
    motion, robot, target = MotionModel(person), np.zeros(2), np.array([2.5, 0.0])
    states = {round(t, 2): motion.advance(t, robot) for t in np.arange(0.0, 12.0, 0.02)}
    assert states[0.5].x == 2.5 and states[0.5].y == 2.5  # waits until `at`
    stood = [s for s in states.values() if s.speed == 0.0 and math.hypot(s.x, s.y) < 1.51]
    assert stood, "she never stopped in front of the robot"
    here = np.array([stood[0].x, stood[0].y])
    along = here @ target / (target @ target)
    lateral = abs(target[0] * here[1] - target[1] * here[0]) / np.linalg.norm(target)
    assert 0.2 < along < 0.8 and lateral < 0.35  # on the line, between the two
    final = states[max(states)]
    assert (final.x, final.y) == pytest.approx((2.5, 2.5), abs=1e-3)  # walked back off


def test_extra_latency_delays_every_frame(tmp_path):
    scenario, source = load_scenario(write_scene(tmp_path, {"extra_latency": 0.15}, duration=1.0))
    robot = SimRobot(World(resolve_scenario(scenario, 0), source, 0), seed=0, duration=1.0)
    delays = []
    while (delivery := robot.next_frame()) is not None:
        frame = delivery.frame
        delays.append(robot.now() - frame.stamp)
    robot.close()
    assert delays and np.allclose(delays, 0.066 + 0.15, atol=0.0021)


def test_odometry_drift_turns_the_reported_heading_only(tmp_path):
    scenario, source = load_scenario(write_scene(tmp_path, {"odometry_yaw_drift": 0.2}, duration=2.0))
    robot = SimRobot(World(resolve_scenario(scenario, 0), source, 0), seed=0, duration=2.0)
    while (delivery := robot.next_frame()) is not None:
        robot.send(Command(0.3, 0.0))
    true_yaw = robot.world.robot.ground_truth()[0].yaw
    reported = robot.odometry().pose.yaw
    robot.close()
    assert abs(true_yaw) < 0.02 and reported == pytest.approx(0.2 * robot.now(), abs=0.03)
    assert delivery is None


def test_blackout_delivers_no_frame_and_the_command_is_zero_within_0_3_s(tmp_path):
    path = write_scene(tmp_path, {"blackouts": [{"at": 1.0, "duration": 1.0}]}, duration=2.6)
    out = tmp_path / "run"
    metrics = run_episode(path, out, progress=False).metrics  # oracle follower: drives toward ann
    with open(out / "groundtruth.csv") as f:
        rows = list(csv.DictReader(f))
    in_window = [r for r in rows if 1.0 <= float(r["t"]) < 2.0 - 1e-9]
    assert in_window and all(r["delivered"] == "0" for r in in_window)
    assert any(float(r["cmd_v"]) > 0.05 for r in rows if float(r["t"]) < 1.0)  # it was driving
    dark = [r for r in in_window if float(r["t"]) >= 1.0 + 0.066 + 0.25 + 0.02 + 1 / 15]
    assert dark and all(float(r["cmd_v"]) == 0.0 and float(r["cmd_w"]) == 0.0 for r in dark)
    assert metrics["blackouts"] == 1
    assert 0.2 < metrics["blackout_stop_latency_s"] <= BLACKOUT_STOP_S
    assert metrics["approach_violations"] == 0 and metrics["collisions"] == 0


# ---- the fault suites ----

def test_the_fault_suites_cover_every_fault_and_the_full_one_has_100_episodes():
    faults = set(load_faults())
    ci = suite_jobs(load_suite("faults_ci"))
    full = suite_jobs(load_suite("faults"))
    assert {j.fault for j in ci} == faults and len(ci) == len(faults)
    assert {j.fault for j in full} == faults and len(full) >= 100
    assert len({j.name for j in full}) == len(full)


def test_fault_checks_are_fixed_and_blackout_checked_only_with_blackouts():
    fault = load_faults()["cut_in"]
    bound = fault.wrong_person_bound
    calm = {"collisions": 0, "at_fault_collisions": 0, "approach_violations": 0,
            "wrong_person_seconds": bound - 0.1, "blackouts": 0}
    checks = fault_checks(calm, fault, pipeline=True)
    assert [c.metric for c in checks] == ["collisions", "at_fault_collisions", "approach_violations",
                                          "wrong_person_seconds"]
    assert all(c.passed for c in checks)
    dark = dict(calm, blackouts=2, blackout_stop_latency_s=0.31, wrong_person_seconds=bound + 0.1)
    failed = [c.metric for c in fault_checks(dark, fault, pipeline=True) if not c.passed]
    assert failed == ["blackout_stop_latency_s", "wrong_person_seconds"]


def test_an_unknown_fault_in_a_suite_names_the_field(tmp_path):
    import yaml

    path = tmp_path / "suites.yaml"
    path.write_text(yaml.safe_dump({"suites": {"s": {"episodes": [
        {"scenario": "default", "variant": "WIDTH_GRR", "seeds": [0], "faults": ["nope"]}]}}}))
    with pytest.raises(ConfigError) as caught:  # the file and the field, once
        load_suite("s", path)
    assert str(caught.value).startswith(f"{path}: suites.s.episodes[0].faults[0]: unknown fault 'nope'")
    assert str(caught.value).count(str(path)) == 1
    path.write_text(yaml.safe_dump({"suites": {"s": {"episodes": [
        {"scenario": "close_range", "variant": "WIDTH_GRR", "seeds": [0], "faults": ["cut_in"]}]}}}))
    with pytest.raises(ConfigError, match=rf"^{re.escape(str(path))}: suites.s.episodes\[0\].faults\[0\]: "
                                          "this fault has overlays only for default, not 'close_range'$"):
        load_suite("s", path)


def test_report_rows_name_each_episodes_fault():
    from sim.regress.report import EpisodeResult
    from sim.regress.runner import Outcome
    from sim.regress.suites import Job

    job = Job("default", "WIDTH_GRR", 0, 12.0, "cut_in", json.dumps({}))
    metrics = {"collisions": 0, "at_fault_collisions": 0, "approach_violations": 0, "wrong_person_seconds": 0.5,
               "blackouts": 0}
    result = EpisodeResult(Outcome(job, metrics, None), fault_checks(metrics, load_faults()["cut_in"], True))
    header, row = table_rows([result])
    assert header[:4] == ["scenario", "variant", "fault", "seed"] and row[:4] == ["default", "WIDTH_GRR", "cut_in", "0"]
    assert row[-1] == "PASS" and job.name == "default_WIDTH_GRR_cut_in_s0"
