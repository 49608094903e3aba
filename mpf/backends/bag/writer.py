"""Writing a ROS 1 bag so that its path holds a complete bag or nothing.

The bag is written into a hidden temporary folder next to the target and renamed onto
it only when closed without error; an error removes it (a killed process leaves only
the hidden folder ``.NAME.*``, never a half-written ``NAME``).
"""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from mpf.backends.bag.messages import to_ns, typestore
from mpf.configio import ConfigError


class BagWriter:
    """Context manager: ``write(topic, msg, t)`` messages (rosbags Noetic types, bag time
    ``t`` s = the header stamp); topics are registered on first use."""

    def __init__(self, path: str | Path, overwrite: bool = False, latched: tuple[str, ...] = ()):
        self.path = Path(path)
        if self.path.exists() and not overwrite:
            raise ConfigError(str(self.path), "", "exists; use --overwrite or another file name")
        if self.path.is_dir():
            raise ConfigError(str(self.path), "", "is a folder; give a bag file name")
        self._latched = set(latched)
        self._connections: dict[str, object] = {}
        self._tmpdir: Path | None = None
        self._writer = None

    def __enter__(self) -> "BagWriter":
        from rosbags.rosbag1 import Writer

        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._tmpdir = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", dir=self.path.parent))
        self._writer = Writer(self._tmpdir / self.path.name)
        self._writer.open()
        return self

    def write(self, topic: str, msg, t: float) -> None:
        store = typestore()
        connection = self._connections.get(topic)
        if connection is None:
            connection = self._writer.add_connection(topic, msg.__msgtype__, typestore=store,
                                                     latching=1 if topic in self._latched else None)
            self._connections[topic] = connection
        self._writer.write(connection, to_ns(t), store.serialize_ros1(msg, msg.__msgtype__))

    def __exit__(self, exc_type, exc, tb) -> None:
        try:
            if exc_type is None:
                self._writer.close()
                os.replace(self._tmpdir / self.path.name, self.path)
            else:
                self._writer.abort()
        finally:
            shutil.rmtree(self._tmpdir, ignore_errors=True)
