import os

os.environ.setdefault("MUJOCO_GL", "egl")


def pytest_ignore_collect(collection_path, config):
    """`-m realtime` alone (make test's second run) imports only the test files that mark a
    test so: importing all of them (torch, MuJoCo, hypothesis) took 7 of its 48 s."""
    if (config.getoption("markexpr") == "realtime" and collection_path.suffix == ".py"
            and collection_path.name.startswith("test_") and "mark.realtime" not in collection_path.read_text()):
        return True
    return None
