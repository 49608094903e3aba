"""The check every ROS command makes first: rospy imports and a ROS master answers."""
from __future__ import annotations

from mpf.configio import ConfigError

INSTALL_HINT = ("install ROS 1 (Debian: ros-core python3-rospy python3-sensor-msgs python3-geometry-msgs "
                "python3-nav-msgs python3-tf2-msgs python3-rosgraph-msgs) and use a venv made with "
                "--system-site-packages")


def require_master(command: str) -> None:
    """Raise a one-line ``ConfigError`` naming ``command`` (e.g. "mpf robot") when rospy
    cannot be imported or no master answers at ROS_MASTER_URI."""
    try:
        import rosgraph
        import rospy  # noqa: F401
    except ImportError:
        raise ConfigError(command, "", f"rospy is not importable: {INSTALL_HINT}") from None
    if not rosgraph.is_master_online():
        raise ConfigError(command, "ROS_MASTER_URI", f"no ROS master answers at {rosgraph.get_master_uri()}; "
                          "start roscore (or set ROS_MASTER_URI) first")
