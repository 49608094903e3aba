"""The live view (sim/view/): a real Foxglove WebSocket client subscribes to every
channel of an ``mpf run --view`` and receives a message on each; the port is freed at
close; bad ports give one line."""
from __future__ import annotations

import json
import os
import re
import socket
import struct
import subprocess
import sys
import time

import pytest

pytest.importorskip("foxglove")
from websockets.sync.client import connect  # noqa: E402

from mpf.cli import main  # noqa: E402
from sim.view.live import TOPICS, ViewServer  # noqa: E402

SUBPROTOCOL = "foxglove.sdk.v1"
"""The subprotocol foxglove-sdk 0.30 speaks (the successor of foxglove.websocket.v1, same ops and framing)."""
MESSAGE_DATA = 0x01


def wait_for_address(proc: subprocess.Popen, timeout: float) -> str:
    """The ws:// address ``mpf run --view`` prints before the episode starts."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            break
        match = re.search(r"ws://localhost:\d+", line)
        if match:
            return match.group(0)
    raise AssertionError(f"no live view address; stderr: {proc.stderr.read()}")


def receive_every_channel(address: str, timeout: float) -> dict[str, int]:
    """Subscribe to every advertised channel; messages received per topic."""
    with connect(address, subprotocols=[SUBPROTOCOL], open_timeout=10) as ws:
        channels: dict[int, str] = {}
        counts: dict[str, int] = {}
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and (len(channels) < len(TOPICS) or min(counts.values(), default=0) == 0):
            frame = ws.recv(timeout=max(0.1, deadline - time.monotonic()))
            if isinstance(frame, str):
                message = json.loads(frame)
                if message["op"] == "advertise":
                    new = [c for c in message["channels"] if c["id"] not in channels]
                    channels.update({c["id"]: c["topic"] for c in new})
                    counts.update({c["topic"]: 0 for c in new})
                    ws.send(json.dumps({"op": "subscribe",
                                        "subscriptions": [{"id": c["id"], "channelId": c["id"]} for c in new]}))
            elif frame[0] == MESSAGE_DATA:
                subscription, log_time = struct.unpack_from("<IQ", frame, 1)
                counts[channels[subscription]] += 1
                assert log_time < 100e9  # sim time (ns), not the wall clock
        return counts


def test_a_client_receives_every_channel_of_a_run(tmp_path):
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    proc = subprocess.Popen([sys.executable, "-m", "mpf.cli", "run", "default", "--pipeline", "WIDTH_GRR",
                             "--seconds", "30", "--out", str(tmp_path / "run"), "--quiet", "--view", "0"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        counts = receive_every_channel(wait_for_address(proc, 120), 120)
    finally:
        proc.kill()
        proc.wait()
    assert sorted(counts) == sorted(TOPICS)
    assert all(n > 0 for n in counts.values()), counts


def test_stop_frees_the_port():
    server = ViewServer(0)
    port = server.port
    server.stop()
    again = ViewServer(port)  # the next run on the same port
    assert again.port == port
    again.stop()


@pytest.mark.parametrize("port", ["abc", "70000", "-1"])
def test_a_bad_port_is_one_line(tmp_path, capsys, port):
    assert main(["run", "--view", port, "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--view" in err and not (tmp_path / "run").exists()


def test_a_busy_port_is_one_line(tmp_path, capsys):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        busy = s.getsockname()[1]
        assert main(["run", "--seconds", "0.5", "--view", str(busy), "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"port {busy}" in err


def test_without_the_extra_the_error_names_it(tmp_path, capsys, monkeypatch):
    for name in [m for m in sys.modules if m == "foxglove" or m.startswith(("foxglove.", "sim.view."))]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "foxglove", None)
    assert main(["run", "--view", "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "[view]" in err


def test_the_gym_env_in_human_mode_serves_every_channel():
    import threading

    from sim.gym.env import PersonFollowingEnv

    env = PersonFollowingEnv("default", obs_mode="pipeline", render_mode="human", view_port=0)
    try:
        env.reset(seed=0)
        port = env._view_server.port
        counts: list[dict[str, int]] = []
        client = threading.Thread(target=lambda: counts.append(receive_every_channel(f"ws://localhost:{port}", 60)))
        client.start()
        steps = 0
        while client.is_alive() and steps < 600:
            _, _, terminated, truncated, _ = env.step(env.action_space.sample() * 0)
            steps += 1
            if terminated or truncated:
                env.reset(seed=steps)
        client.join()
        assert env.render() is None
    finally:
        env.close()
    assert sorted(counts[0]) == sorted(TOPICS) and all(n > 0 for n in counts[0].values()), counts
    ViewServer(port).stop()  # close freed the port
