"""`mpf sim-ros` and `mpf robot` as separate processes over a real roscore.

One run of the default scenario (real-time pacing, sim time on /clock) serves every
check (one test, so that pytest-xdist never starts the run twice): the robot follows
for 12 s (through the look-alike's crossing and the third person's entry), then an
e-stop (12.0-12.6 s), a camera stop (14.5-15.5 s) and SIGTERM to the robot node (16.5 s)
come from a probe node at those sim times. Each check reads the
run's logs: sim-ros's metrics.json and commands.csv (every /cmd_vel Twist with its
arrival sim time) and the probe's action log.
"""
from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest

SECONDS = 13.0
"""Sim seconds of the run (real time: each one is a wall second). It was 25.5 with 20 s of
following, then 17.5 with 12 s (226 target points and a 10.7 m path); 8 s before the
e-stop keep the same following thresholds with room (the target walks from t = 2 s)."""
E_STOP_ON, E_STOP_OFF = 8.0, 8.6
CAMERA_OFF, CAMERA_ON = 10.0, 11.0
SIGTERM_AT = 12.0
RUN_TIMEOUT = 240.0
"""Wall seconds the whole run may take (about 30 s on an idle 2-core box)."""
TICK = 1.0 / 20.0
"""The robot node's cmd_vel timer period (s, the config's default rate)."""
CLOCK_STEP = 0.02
"""Resolution of the sim clock as the nodes see it (s): /clock comes at 50 Hz."""
TRANSPORT = 0.05
"""Allowance (sim s) for the e-stop's and the Twist's way between processes on a loaded box."""

ROBOT_CONFIG = "detections_topic: /mpf/detections\n"


def _start(args: list[str], env: dict, log: Path, **kwargs) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, *args], env=env, stdout=open(log, "w"),
                            stderr=subprocess.STDOUT, start_new_session=True, **kwargs)


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


def run_scenario(ros_env: dict, tmp: Path) -> dict:
    (tmp / "robot.yaml").write_text(ROBOT_CONFIG)
    root = Path(__file__).parents[2]
    sim = subprocess.Popen(
        [sys.executable, "-m", "mpf", "sim-ros", "default", "--seconds", str(SECONDS), "--out", str(tmp / "sim"),
         "--wait-for-robot", "120", "--quiet"],
        env=ros_env, cwd=root, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        start_new_session=True)
    ready, sim_lines = threading.Event(), []

    def read_sim() -> None:
        for line in sim.stdout:
            sim_lines.append(line)
            if "ready" in line:
                ready.set()
        ready.set()

    reader = threading.Thread(target=read_sim, daemon=True)
    reader.start()
    procs = [sim]
    try:
        assert ready.wait(120) and sim.poll() is None, "".join(sim_lines)
        robot = _start(["-m", "mpf", "robot", "--config", str(tmp / "robot.yaml"), "--stats", str(tmp / "stats.json")],
                       ros_env, tmp / "robot.log", cwd=root)
        procs.append(robot)
        probe = _start(["-m", "tests.ros.probe", "--log", str(tmp / "probe.log"),
                        "--at", str(E_STOP_ON), "/e_stop", "true", "--at", str(E_STOP_OFF), "/e_stop", "false",
                        "--at", str(CAMERA_OFF), "/sim/camera_enabled", "false",
                        "--at", str(CAMERA_ON), "/sim/camera_enabled", "true",
                        "--kill-at", str(SIGTERM_AT), str(robot.pid)], ros_env, tmp / "probe.log.out", cwd=root)
        procs.append(probe)
        sim.wait(RUN_TIMEOUT)
        reader.join(10)
        robot_rc = robot.wait(30)
        probe.wait(30)
    finally:
        for proc in procs:
            _stop(proc)
    assert sim.returncode == 0, "".join(sim_lines)
    with open(tmp / "sim" / "commands.csv") as f:
        commands = [(float(r["t"]), float(r["v"]), float(r["w"])) for r in csv.DictReader(f)]
    actions = {}
    for line in (tmp / "probe.log").read_text().splitlines():
        t, what, *value = line.split()
        actions[(what, *value)] = float(t)
    return {"metrics": json.loads((tmp / "sim" / "metrics.json").read_text()), "commands": commands,
            "actions": actions, "robot_rc": robot_rc, "robot_log": (tmp / "robot.log").read_text(),
            "stats": json.loads((tmp / "stats.json").read_text())}


def _zero(command) -> bool:
    return command[1] == 0.0 and command[2] == 0.0


def _moving_before(commands, t: float) -> bool:
    """Some command in the second before ``t`` was not zero (so a stop after it means something)."""
    return any(not _zero(c) for c in commands if t - 1.0 <= c[0] < t)


def _zero_between(commands, start: float, end: float) -> bool:
    """Commands kept coming in [start, end) (sim s) and every one of them was zero.

    (On a loaded box the image watchdog may also zero single commands before ``start``;
    what matters is that none moves the robot after it.)"""
    window = [c for c in commands if start <= c[0] < end]
    return len(window) >= (end - start) / (2 * TICK) and all(_zero(c) for c in window)


def check_following(run, min_seconds: float = SECONDS - 0.5, min_points: int = 100, min_path: float = 4.0):
    """The robot node found the target and drove after her; the defaults are this run's
    (13 s), the roslaunch test passes those of its shorter run."""
    m = run["metrics"]
    assert m["sim_seconds"] >= min_seconds
    assert m["target_correct_ratio"] >= 0.95, m
    assert m["target_points"] >= min_points, m  # not a handful of lucky points (~15 frames/s are published)
    assert m["collisions"] == 0
    assert m["path_length_m"] > min_path  # it drove after her down the corridor
    assert run["stats"]["frames"] >= min_points, run["stats"]


def check_e_stop_zeroes_the_command_within_one_timer_period(run):
    t_on, t_off = run["actions"][("/e_stop", "True")], run["actions"][("/e_stop", "False")]
    commands = run["commands"]
    assert _moving_before(commands, t_on)
    assert _zero_between(commands, t_on + TICK + 2 * CLOCK_STEP + TRANSPORT, t_off)


def check_a_stopped_camera_zeroes_the_command_within_half_a_second(run):
    off = next(e for e in run["metrics"]["camera_events"] if not e["enabled"])
    back = next(e for e in run["metrics"]["camera_events"] if e["enabled"])
    commands = run["commands"]
    assert _moving_before(commands, off["last_image_t"])
    assert _zero_between(commands, off["last_image_t"] + 0.5, back["t"])


def check_sigterm_leaves_a_zero_command_last(run):
    t_kill = next(t for (what, *_), t in run["actions"].items() if what == "kill")
    commands = run["commands"]
    assert _moving_before(commands, t_kill)
    assert commands[-1][0] > t_kill and _zero(commands[-1])
    assert run["robot_rc"] == 0, run["robot_log"][-2000:]


CHECKS = (check_following, check_e_stop_zeroes_the_command_within_one_timer_period,
          check_a_stopped_camera_zeroes_the_command_within_half_a_second,
          check_sigterm_leaves_a_zero_command_last)


@pytest.mark.realtime  # two real-time ROS processes: a busy second test worker starves them
def test_sim_ros_and_the_robot_node_follow_stop_and_shut_down_safely(ros_env, tmp_path):
    run = run_scenario(ros_env, tmp_path)
    failed = []
    for check in CHECKS:
        try:
            check(run)
        except AssertionError as exc:
            failed.append(f"{check.__name__}: {exc}")
    assert not failed, "\n".join(failed)
