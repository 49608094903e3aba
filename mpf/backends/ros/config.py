"""Configuration of the ROS 1 robot node (``mpf robot --config FILE``).

Every field has a default, so an empty file runs the paper's pipeline on a Dingo with a
RealSense: topic names and frames from ``mpf.backends.topics``, limits from
``mpf.safety.SafetyConfig``, the camera mount of the simulated Dingo (camera_link
0.88 m above base_link, level) unless TF gives one. Default topic names are relative
(``cmd_vel``): rospy resolves them in the node's namespace, so in the root namespace
they are the absolute names of ``mpf.backends.topics`` and under roslaunch's ``ns=`` or
``<remap>`` they move with the node. The same fields may come from the ROS parameter
server as the dict ``~config`` (``with_overrides``).
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

from mpf.backends import topics
from mpf.camera import CameraMount
from mpf.configio import ConfigError, load, read_yaml
from mpf.safety import SafetyConfig


NAME = re.compile(r"^[~/]?[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*$")
"""A ROS 1 graph resource name: relative, absolute (/) or private (~)."""


def _relative(name: str) -> str:
    """An absolute default name as a name relative to the node's namespace."""
    return name.lstrip("/")


def check_name(name: str, what: str) -> None:
    """Raise ValueError unless ``name`` is a legal ROS 1 topic name."""
    if not NAME.match(name):
        raise ValueError(f"{what}: {name!r} is not a ROS topic name (letters, digits, _ and /, "
                         "starting with a letter, / or ~)")


@dataclass(frozen=True)
class TopicsConfig:
    """Topic names the node subscribes to and publishes (relative ones resolve in the
    node's namespace)."""

    image: str = field(default=_relative(topics.IMAGE), metadata=dict(
        doc="colour image (sensor_msgs/Image, rgb8, bgr8 or mono8); with transport compressed, "
            "the sensor_msgs/CompressedImage topic is this name + /compressed"))
    transport: Literal["raw", "compressed"] = field(default="raw", metadata=dict(
        doc="raw: sensor_msgs/Image; compressed: sensor_msgs/CompressedImage (jpeg or png)"))
    camera_info: str = field(default=_relative(topics.CAMERA_INFO), metadata=dict(
        doc="sensor_msgs/CameraInfo of the colour stream (the intrinsics come only from it)"))
    odometry: str = field(default=_relative(topics.ODOMETRY), metadata=dict(doc="nav_msgs/Odometry of base_link in odom"))
    cmd_vel: str = field(default=_relative(topics.CMD_VEL), metadata=dict(doc="geometry_msgs/Twist base command (published)"))
    e_stop: str = field(default=_relative(topics.E_STOP), metadata=dict(doc="std_msgs/Bool, true stops the robot"))
    pause: str = field(default=_relative(topics.PAUSE), metadata=dict(doc="std_msgs/Bool, true pauses following, false resumes"))
    target: str = field(default=_relative(topics.TARGET), metadata=dict(
        doc="geometry_msgs/PointStamped target position in the odom frame (published)"))
    reid_state: str = field(default=_relative(topics.REID_STATE), metadata=dict(doc="std_msgs/String Re-ID state (published)"))
    debug_image: str = field(default=_relative(topics.DEBUG_IMAGE), metadata=dict(
        doc="sensor_msgs/Image rgb8 with tracks and target drawn (published when debug_image is true)"))

    def __post_init__(self):
        for name in ("image", "camera_info", "odometry", "cmd_vel", "e_stop", "pause", "target",
                     "reid_state", "debug_image"):
            check_name(getattr(self, name), name)

    def image_topic(self) -> str:
        """The topic actually subscribed for images."""
        return self.image + "/compressed" if self.transport == "compressed" else self.image


@dataclass(frozen=True)
class FramesConfig:
    """TF frame names (REP-105; the robot base is base_link)."""

    odom: str = field(default=topics.ODOM_FRAME, metadata=dict(doc="odometry frame; the target is published in it"))
    optical: str = field(default=topics.OPTICAL_FRAME, metadata=dict(
        doc="colour camera optical frame; its pose in base_link is looked up in /tf_static"))


@dataclass(frozen=True)
class RobotNodeConfig:
    """Everything ``mpf robot`` needs; load with ``load_robot_config``."""

    topics: TopicsConfig = field(default_factory=TopicsConfig)
    frames: FramesConfig = field(default_factory=FramesConfig)
    safety: SafetyConfig = field(default_factory=SafetyConfig, metadata=dict(
        doc="limits and watchdogs every published command passes"))
    rate: float = field(default=20.0, metadata=dict(
        doc="rate of the cmd_vel timer (runs whether or not images arrive)", unit="Hz", range=(5.0, 100.0)))
    pipeline: str = field(default="WIDTH_GRR", metadata=dict(
        doc="pipeline variant (as mpf run --pipeline); --pipeline overrides it"))
    pipeline_config: str | None = field(default=None, metadata=dict(
        doc="pipeline YAML (as mpf run --config), relative to this file"))
    detections_topic: str | None = field(default=None, metadata=dict(
        doc="PointCloud2 detection rows (topics.DETECTION_FIELDS) of an external detector, matched "
            "to the image by header stamp; null: the pipeline's own image detector (pipeline detector.kind)"))
    sync_queue: int = field(default=10, metadata=dict(
        doc="images and detection messages kept while waiting for their partner", range=(1, 100)))
    camera_mount: CameraMount = field(default_factory=CameraMount, metadata=dict(
        doc="camera_link pose in base_link (m, rad), used when TF gives none; default the Dingo riser"))
    mount_from_tf: bool = field(default=True, metadata=dict(
        doc="read the base -> optical frame transform from /tf_static at start-up"))
    tf_wait: float = field(default=2.0, metadata=dict(
        doc="how long to wait for that transform", unit="s", range=(0.0, 60.0)))
    debug_image: bool = field(default=False, metadata=dict(doc="publish the debug image"))
    seed: int = field(default=0, metadata=dict(doc="seed of the Re-ID sample draws"))
    warn_period: float = field(default=5.0, metadata=dict(
        doc="at most one warning per kind of bad input per this period", unit="s", range=(0.0, 3600.0)))

    def __post_init__(self):
        if self.detections_topic is not None:
            check_name(self.detections_topic, "detections_topic")


def load_robot_config(path: str | Path | None) -> RobotNodeConfig:
    """The node config in YAML file ``path`` (None: all defaults); ``pipeline_config`` is
    made absolute relative to the file. Raises ConfigError on any bad field."""
    if path is None:
        return RobotNodeConfig()
    data = read_yaml(path)
    if data is not None and not isinstance(data, dict):
        raise ConfigError(str(path), "", f"expected a mapping at the top level, got {type(data).__name__}")
    return _found_pipeline_config(load(RobotNodeConfig, data, str(path)), Path(path).parent, str(path))


def _found_pipeline_config(cfg: RobotNodeConfig, folder: Path, source: str) -> RobotNodeConfig:
    """``cfg`` with its ``pipeline_config`` made absolute relative to ``folder``; raises
    ConfigError naming ``source`` when that file does not exist."""
    if cfg.pipeline_config is None:
        return cfg
    resolved = (folder / cfg.pipeline_config).resolve()
    if not resolved.is_file():
        raise ConfigError(source, "pipeline_config", f"{cfg.pipeline_config!r}: file not found")
    return replace(cfg, pipeline_config=str(resolved))


def with_overrides(cfg: RobotNodeConfig, params: Any, source: str) -> RobotNodeConfig:
    """``cfg`` with the fields of ``params`` (the parameter server's ``~config`` dict,
    None: none) replacing its own; ``source`` names the parameter in errors.
    ``pipeline_config`` there is absolute or relative to the working directory."""
    if params is None:
        return cfg
    if not isinstance(params, dict):
        raise ConfigError(source, "", f"expected a dict of RobotNodeConfig fields, got {type(params).__name__}")
    merged = load(RobotNodeConfig, params, source, base=cfg)
    return _found_pipeline_config(merged, Path.cwd(), source) if "pipeline_config" in params else merged
