"""An open bag (ROS 1 file, or rosbag2 folder with sqlite3 or MCAP storage, through
rosbags' AnyReader with the definitions the bag carries): its topics and its messages,
decoded, with damage counted.

A bag whose index cannot be read (truncated, not closed, damaged index) is rejected
with a one-line ConfigError. A message that does not deserialize is skipped and counted
per topic; a damaged record in the middle of the data ends the reading there, and the
indexed messages that could not be read are counted as ``unreadable``.
"""
from __future__ import annotations

import struct
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from rosbags.highlevel import AnyReader, AnyReaderError
from rosbags.rosbag1 import ReaderError as Reader1Error
from rosbags.rosbag2 import ReaderError as Reader2Error

from mpf.backends.bag.formats import bag_location
from mpf.configio import ConfigError


@dataclass(frozen=True)
class TopicInfo:
    """A topic of the bag: message type (rosbags' name, e.g. sensor_msgs/msg/Image) and count."""

    msgtype: str
    count: int

    @property
    def ros1_type(self) -> str:
        """The type as ROS 1 writes it: sensor_msgs/Image."""
        return self.msgtype.replace("/msg/", "/")


DAMAGE = (struct.error, AssertionError, EOFError, ValueError, KeyError, IndexError, OSError)
"""What rosbags and its decompressors raise, besides their reader errors, on damaged bytes."""
READ_ERRORS = (AnyReaderError, Reader1Error, Reader2Error)


class BagFile:
    """A bag opened for reading (a ROS 1 file ``NAME.bag``, a rosbag2 folder or the
    .db3/.mcap file in one); use as a context manager.

    ``skipped`` counts per topic the messages that did not deserialize (or that a
    consumer rejected through ``skip``); ``unreadable`` counts the indexed messages after
    a damaged record that could not be reached.
    """

    def __init__(self, path: str | Path):
        self.path = Path(path)
        if not self.path.exists():
            raise ConfigError(str(self.path), "", "bag file not found")
        location, self.kind = bag_location(self.path)
        if self.kind == "ROS 1" and location.suffix != ".bag":
            raise ConfigError(str(self.path), "", "not a bag: a ROS 1 bag is a file NAME.bag, a ROS 2 bag a "
                              "folder with metadata.yaml")
        try:
            self._reader = AnyReader([location])
            self._reader.open()
        except (*READ_ERRORS, *DAMAGE) as exc:
            reason = " ".join(str(exc).split())[:160] or type(exc).__name__
            fix = "needs `rosbag reindex` first" if self.kind == "ROS 1" else "needs `ros2 bag reindex` first"
            raise ConfigError(str(self.path), "", f"not a readable {self.kind} bag ({reason}); a truncated or "
                              f"unclosed bag {fix}") from None
        self.topics = {name: TopicInfo(info.msgtype or "?", info.msgcount)
                       for name, info in self._reader.topics.items()}
        self.seconds = self._reader.duration * 1e-9 if self._reader.message_count else 0.0
        """Span of the bag's message times (s)."""
        self.skipped: Counter[str] = Counter()
        self.unreadable = 0

    def __enter__(self) -> "BagFile":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        self._reader.close()

    def describe(self) -> str:
        """The topics as one line: ``name:type`` separated by commas (or ``none``)."""
        return ", ".join(f"{n}:{i.ros1_type}" for n, i in sorted(self.topics.items())) or "none"

    def require(self, topics: dict[str, tuple[str, ...]], purpose: str) -> None:
        """Raise ConfigError (listing the bag's topics) unless every topic exists with one
        of its allowed types."""
        bad = [f"{name} ({' or '.join(t.replace('/msg/', '/') for t in types)})"
               for name, types in topics.items()
               if name not in self.topics or self.topics[name].msgtype not in types]
        if bad:
            raise ConfigError(str(self.path), "", f"{purpose} needs topic(s) {', '.join(bad)}; "
                              f"the bag has: {self.describe()}")

    def has(self, topic: str, types: tuple[str, ...]) -> bool:
        return topic in self.topics and self.topics[topic].msgtype in types

    def skip(self, topic: str) -> None:
        """Count one message of ``topic`` that a consumer could not use."""
        self.skipped[topic] += 1

    def messages(self, topics: list[str]) -> Iterator[tuple[str, str, object]]:
        """(topic, msgtype, message) of ``topics`` in bag-time order, damaged ones skipped."""
        connections = [c for c in self._reader.connections if c.topic in topics]
        if not connections:
            return
        total = sum(c.msgcount for c in connections)
        seen = 0
        stream = self._reader.messages(connections=connections)
        while True:
            try:
                connection, _, raw = next(stream)
            except StopIteration:
                return
            except (*READ_ERRORS, *DAMAGE):
                self.unreadable += total - seen
                return
            seen += 1
            try:
                msg = self._reader.deserialize(raw, connection.msgtype)
            except (*READ_ERRORS, *DAMAGE):
                self.skip(connection.topic)
                continue
            yield connection.topic, connection.msgtype, msg

    def damage(self) -> dict:
        """Counts of what was skipped so far: per topic, and unreadable."""
        return {"skipped_messages": dict(sorted(self.skipped.items())), "unreadable_messages": self.unreadable}
