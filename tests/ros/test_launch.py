"""The robot node as roslaunch starts it: its arguments, namespaced and remapped topic
names, ``~config`` from the parameter server, and sim_robot.launch following in the
simulator. The launch tests run ``roslaunch -p PORT``: its own master on a free port."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.ros.conftest import free_port
from tests.ros.test_end_to_end import check_following

ROOT = Path(__file__).parents[2]
SECONDS = 8.0
"""Sim seconds of the launched run (the target walks from t = 2 s at 0.75 m/s: 4.5 m by
8 s; the robot node's following in detail is test_end_to_end's)."""
LAUNCH_TIMEOUT = 180.0
"""Wall seconds the launched run may take (about 20 s on an idle 2-core box)."""
NODE_UP_TIMEOUT = 90.0
"""Wall seconds the robot node may take to register its topics (imports, pipeline)."""


@pytest.fixture
def launch_env(tmp_path) -> dict:
    """Environment for ``roslaunch -p PORT``: the repository on ROS_PACKAGE_PATH and this
    Python first on PATH (scripts/mpf_node runs the ``python3`` it finds)."""
    pytest.importorskip("rospy", reason="ROS 1 is not installed (Debian: ros-core python3-rospy)")
    if subprocess.run(["which", "roslaunch"], capture_output=True).returncode != 0:
        pytest.skip("roslaunch is not on PATH (Debian: python3-roslaunch)")
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1",
               ROS_HOME=str(tmp_path / "roshome"), ROS_PACKAGE_PATH=str(ROOT),
               PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}",
               PYTHONPATH=str(ROOT), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"), PYTHONUNBUFFERED="1")
    env.pop("ROS_HOSTNAME", None)
    env["MPF_TEST_PORT"] = str(port)
    return env


def roslaunch(env: dict, log: Path, launch: str, *args: str) -> subprocess.Popen:
    return subprocess.Popen(["roslaunch", "-p", env["MPF_TEST_PORT"], "mpf_testbed", launch, *args],
                            env=env, cwd=ROOT, stdout=open(log, "w"), stderr=subprocess.STDOUT,
                            start_new_session=True)


def stop(proc: subprocess.Popen) -> None:
    """SIGINT (roslaunch then stops its nodes and master), SIGKILL if it hangs."""
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def test_roslaunch_arguments_are_taken_out_before_parsing(tmp_path, capsys):
    pytest.importorskip("rospy", reason="ROS 1 is not installed (Debian: python3-rospy)")
    from mpf.cli import main, without_ros_arguments

    assert without_ros_arguments(["robot", "--stats", "s.json", "__name:=mpf_robot", "__log:=robot.log",
                                  "cmd_vel:=/base/cmd_vel"]) == ["robot", "--stats", "s.json"]
    assert without_ros_arguments(["run", "x:=y"]) == ["run", "x:=y"]  # only the ROS node commands
    bad = tmp_path / "robot.yaml"
    bad.write_text("rate: 1000\n")
    # The case: roslaunch's arguments made argparse exit 2 ("unrecognized arguments").
    assert main(["robot", "--config", str(bad), "__name:=mpf_robot", "__log:=robot.log"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "rate" in err and "unrecognized" not in err


def test_default_topic_names_are_relative_and_the_documented_ones_at_the_root():
    rosgraph = pytest.importorskip("rosgraph", reason="ROS 1 is not installed (Debian: python3-rosgraph)")
    from mpf.backends import topics
    from mpf.backends.ros.config import TopicsConfig

    t = TopicsConfig()
    names = {t.image: topics.IMAGE, t.camera_info: topics.CAMERA_INFO, t.odometry: topics.ODOMETRY,
             t.cmd_vel: topics.CMD_VEL, t.e_stop: topics.E_STOP, t.pause: topics.PAUSE, t.target: topics.TARGET,
             t.reid_state: topics.REID_STATE, t.debug_image: topics.DEBUG_IMAGE}
    for name, documented in names.items():
        assert not name.startswith("/")
        assert rosgraph.names.resolve_name(name, "/mpf_robot") == documented
        assert rosgraph.names.resolve_name(name, "/r1/mpf_robot") == "/r1" + documented


def _graph(env: dict) -> tuple[dict, dict]:
    """Publishers and subscribers per topic, from the master."""
    import rosgraph

    pubs, subs, _ = rosgraph.Master("/pytest", master_uri=env["ROS_MASTER_URI"]).getSystemState()
    return {t: set(n) for t, n in pubs}, {t: set(n) for t, n in subs}


def test_mpf_robot_launch_applies_the_namespace_remaps_and_the_config_parameter(launch_env, tmp_path):
    node = "/r1/follower"
    proc = roslaunch(launch_env, tmp_path / "launch.log", "mpf_robot.launch", "ns:=r1", "name:=follower",
                     "cmd_vel:=base/cmd_vel", "params:={detections_topic: people, mount_from_tf: false}")
    subscribed = ("/r1/camera/color/image_raw", "/r1/camera/color/camera_info", "/r1/odometry/filtered",
                  "/r1/e_stop", "/r1/mpf/pause", "/r1/people")  # people: ~config's detections_topic
    published = ("/r1/base/cmd_vel", "/r1/mpf/target", "/r1/mpf/reid_state")
    try:
        deadline = time.monotonic() + NODE_UP_TIMEOUT
        while True:  # the node registers its topics one by one: wait for all of them
            try:
                pubs, subs = _graph(launch_env)
            except OSError:  # the master is not up yet
                pubs, subs = {}, {}
            missing = ([t for t in subscribed if node not in subs.get(t, ())]
                       + [t for t in published if node not in pubs.get(t, ())])
            if not missing:
                break
            assert proc.poll() is None and time.monotonic() < deadline, \
                (missing, (tmp_path / "launch.log").read_text()[-3000:])
            time.sleep(0.5)
        assert node not in subs.get("/tf_static", ())  # ~config's mount_from_tf: false
    finally:
        stop(proc)


@pytest.mark.realtime  # two real-time ROS processes: a busy second test worker starves them
def test_sim_robot_launch_follows_in_the_simulator(launch_env, tmp_path):
    proc = roslaunch(launch_env, tmp_path / "launch.log", "sim_robot.launch", f"seconds:={SECONDS}",
                     f"out:={tmp_path / 'sim'}", f"stats:={tmp_path / 'stats.json'}")
    try:
        proc.wait(LAUNCH_TIMEOUT)  # the sim node is required: its end ends the launch
    finally:
        stop(proc)
    log = (tmp_path / "launch.log").read_text()
    assert (tmp_path / "sim" / "metrics.json").is_file(), log[-3000:]
    assert (tmp_path / "stats.json").is_file(), log[-3000:]  # written when the node stops cleanly
    run = {"metrics": json.loads((tmp_path / "sim" / "metrics.json").read_text()),
           "stats": json.loads((tmp_path / "stats.json").read_text())}
    check_following(run, min_seconds=SECONDS - 0.5, min_points=40, min_path=2.0)
