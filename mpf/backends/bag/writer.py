"""Writing a bag (ROS 1 file, or rosbag2 folder with sqlite3 or MCAP storage: see
``formats``) so that its path holds a complete bag or nothing.

The bag is written into a hidden temporary folder next to the target and renamed onto
it only when closed without error; an error removes it (a killed process leaves only
the hidden folder ``.NAME.*``, never a half-written ``NAME``). Every box cloud written
also gets its Foxglove image annotation (``annotations.BoxAnnotations``).
"""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from mpf.backends.bag import formats
from mpf.backends.bag.annotations import BoxAnnotations
from mpf.backends.bag.messages import to_ns
from mpf.configio import ConfigError

QOS_DEPTH = 1
"""History depth (keep last) of the QoS recorded for each topic of a rosbag2."""


class BagWriter:
    """Context manager: ``write(topic, msg, t)`` messages (built by ``messages``' encoders,
    Noetic types; bag time ``t`` s = the header stamp) in bag format ``fmt``; topics are
    registered on first use, ``latched`` ones latched (ROS 1) or transient-local (ROS 2)."""

    def __init__(self, path: str | Path, overwrite: bool = False, latched: tuple[str, ...] = (),
                 fmt: str = formats.DEFAULT):
        self.path, self.format = Path(path), formats.check_format(fmt)
        if self.path.exists() and not overwrite:
            raise ConfigError(str(self.path), "", "exists; use --overwrite or another name")
        if self.format == "ros1" and self.path.is_dir():
            raise ConfigError(str(self.path), "", "is a folder; give a bag file name")
        if self.format != "ros1" and self.path.is_file():
            raise ConfigError(str(self.path), "", f"is a file; a {fmt} bag is a folder")
        if self.format != "ros1" and self.path.is_dir() and not (self.path / "metadata.yaml").is_file():
            raise ConfigError(str(self.path), "", "is a folder but not a ROS 2 bag (no metadata.yaml); "
                              "not replacing it")
        self._latched = set(latched)
        self._store = formats.typestore(self.format)
        self._annotations = BoxAnnotations()
        self._connections: dict[str, object] = {}
        self._tmpdir: Path | None = None
        self._writer = None

    def __enter__(self) -> "BagWriter":
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._tmpdir = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", dir=self.path.parent))
        self._writer = self._open(self._tmpdir / self.path.name)
        return self

    def _open(self, target: Path):
        if self.format == "ros1":
            from rosbags.rosbag1 import Writer

            writer = Writer(target)
        else:
            from rosbags.rosbag2 import StoragePlugin, Writer

            plugin = StoragePlugin.MCAP if self.format == "mcap" else StoragePlugin.SQLITE3
            writer = Writer(target, version=formats.ROSBAG2_VERSION, storage_plugin=plugin)
        writer.open()
        return writer

    def write(self, topic: str, msg, t: float) -> None:
        """Write ``msg`` on ``topic`` at bag time ``t`` (s), and the annotations it brings."""
        self._write(topic, msg, t)
        for name, extra in self._annotations.derived(topic, msg, formats.typestore("ros1")):
            self._write(name, extra, t)

    def _write(self, topic: str, msg, t: float) -> None:
        store = self._store
        if self.format != "ros1":
            msg = formats.to_store(msg, store)
        connection = self._connections.get(topic)
        if connection is None:
            connection = self._connect(topic, msg.__msgtype__)
            self._connections[topic] = connection
        data = (store.serialize_ros1(msg, msg.__msgtype__) if self.format == "ros1"
                else store.serialize_cdr(msg, msg.__msgtype__))
        self._writer.write(connection, to_ns(t), data)

    def _connect(self, topic: str, msgtype: str):
        latched = topic in self._latched
        if self.format == "ros1":
            return self._writer.add_connection(topic, msgtype, typestore=self._store, latching=1 if latched else None)
        return self._writer.add_connection(topic, msgtype, typestore=self._store,
                                           offered_qos_profiles=[_qos(latched)])

    def __exit__(self, exc_type, exc, tb) -> None:
        try:
            if exc_type is None:
                self._writer.close()
                if self.path.is_dir():  # an old rosbag2 being overwritten (checked in __init__)
                    shutil.rmtree(self.path)
                os.replace(self._tmpdir / self.path.name, self.path)
            elif self.format == "ros1":
                self._writer.abort()
        finally:
            shutil.rmtree(self._tmpdir, ignore_errors=True)


def _qos(latched: bool):
    """The QoS a rosbag2 records for a topic: reliable, keep last 1, transient-local
    when latched (what ``ros2 bag play`` offers again), else volatile."""
    from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness, QosReliability,
                                    QosTime)

    zero = QosTime(0, 0)
    return Qos(QosHistory.KEEP_LAST, QOS_DEPTH, QosReliability.RELIABLE,
               QosDurability.TRANSIENT_LOCAL if latched else QosDurability.VOLATILE, zero, zero,
               QosLiveliness.AUTOMATIC, zero, False)


def bag_bytes(path: Path) -> int:
    """Size of a bag (B): the file, or every file of a rosbag2 folder."""
    if path.is_dir():
        return sum(f.stat().st_size for f in path.rglob("*") if f.is_file())
    return path.stat().st_size
