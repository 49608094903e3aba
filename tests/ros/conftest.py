"""A roscore on a free loopback port per test module, and the environment that points
subprocesses at it. Tests that need it skip, with the reason, when ROS 1 is missing."""
from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import time

import pytest

MASTER_START_TIMEOUT = 30.0
"""Wall seconds roscore may take to answer (about 3 s on an idle 2-core box)."""


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _master_online(uri: str) -> bool:
    import rosgraph

    try:
        rosgraph.Master("/pytest", master_uri=uri).getPid()
        return True
    except Exception:
        return False


@pytest.fixture(scope="module")
def ros_env(tmp_path_factory) -> dict:
    """Environment for subprocesses with a fresh roscore (ROS_MASTER_URI, ROS_IP, ROS_HOME)."""
    pytest.importorskip("rospy", reason="ROS 1 is not installed (Debian: ros-core python3-rospy)")
    if shutil.which("roscore") is None:
        pytest.skip("roscore is not on PATH (Debian: ros-core)")
    home = tmp_path_factory.mktemp("roshome")
    port = free_port()
    uri = f"http://127.0.0.1:{port}"
    env = dict(os.environ, ROS_MASTER_URI=uri, ROS_IP="127.0.0.1", ROS_HOME=str(home),
               ROS_LOG_DIR=str(home / "log"), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"),
               PYTHONUNBUFFERED="1")
    env.pop("ROS_HOSTNAME", None)
    log = open(home / "roscore.log", "w")
    proc = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)
    deadline = time.monotonic() + MASTER_START_TIMEOUT
    while not _master_online(uri):
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            log.close()
            pytest.fail(f"roscore -p {port} did not start: {(home / 'roscore.log').read_text()[-2000:]}")
        time.sleep(0.1)
    yield env
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(15)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    log.close()
