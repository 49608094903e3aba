"""Bag formats: which rosbags writer, typestore and serialization each uses.

- ``ros1``: a ROS 1 bag file (format 2.0), Noetic message definitions (``messages.typestore``);
- ``ros2``: a rosbag2 folder (metadata.yaml + sqlite3 .db3), Humble definitions, CDR;
- ``mcap``: a rosbag2 folder whose storage is one MCAP file, Humble definitions, CDR
  (the .mcap inside opens in Foxglove on its own).

The encoders (``mpf.backends.bag.messages``) build Noetic messages; ``to_store`` rebuilds
one as the same-named type of another typestore, field by field: fields the target lacks
are dropped (Header.seq), a target field may take a source field of the upper-case name
(CameraInfo's d, k, r, p are ROS 1's D, K, R, P).
"""
from __future__ import annotations

import dataclasses
from functools import lru_cache
from pathlib import Path

from mpf.backends.bag import foxglove
from mpf.backends.bag.messages import typestore as ros1_typestore
from mpf.configio import ConfigError

FORMATS = ("ros1", "ros2", "mcap")
DEFAULT = "ros1"
ROSBAG2_VERSION = 9
"""metadata.yaml version rosbags writes (it writes 8 or 9)."""


def check_format(fmt: str) -> str:
    """``fmt`` if it is one of FORMATS, else a one-line ConfigError."""
    if fmt not in FORMATS:
        raise ConfigError("--format", "", f"{fmt!r} is not allowed; expected one of {', '.join(FORMATS)}")
    return fmt


@lru_cache(maxsize=1)
def ros2_typestore():
    """ROS 2 Humble's typestore plus the foxglove_msgs types."""
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)  # it has tf2_msgs, unlike rosbags' Noetic store
    foxglove.register(store)
    return store


def typestore(fmt: str):
    """The typestore messages of format ``fmt`` are written with."""
    return ros1_typestore() if fmt == "ros1" else ros2_typestore()


def to_store(msg, store):
    """Message ``msg`` (any rosbags typestore) as ``store``'s type of the same name."""
    cls = store.types[msg.__msgtype__]
    values = {}
    for f in dataclasses.fields(cls):
        if f.name == "__msgtype__":
            continue
        source = f.name if hasattr(msg, f.name) else f.name.upper()
        values[f.name] = _converted(getattr(msg, source), store)
    return cls(**values)


def _converted(value, store):
    if hasattr(value, "__msgtype__"):
        return to_store(value, store)
    if isinstance(value, list):
        return [_converted(v, store) for v in value]
    return value


def bag_location(path: Path) -> tuple[Path, str]:
    """(path rosbags opens, "ROS 1" or "ROS 2") for a bag given as a ROS 1 file, a
    rosbag2 folder, or the .db3/.mcap file inside one."""
    if path.is_file() and (path.parent / "metadata.yaml").is_file() and path.suffix in (".db3", ".mcap"):
        return path.parent, "ROS 2"
    if path.is_dir():
        return path, "ROS 2"
    return path, "ROS 1"
