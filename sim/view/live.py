"""``LiveView``: the observer that serves an episode to Foxglove, live, at sim time.

Per delivered frame (stamped with its capture time): the image, its calibration, the
pipeline's boxes (``sim.view.image``), the transform tree and the 3-D scene
(``sim.view.scene``), the Re-ID state and the distance to the target; per base control
step (50 Hz), the command in force. Message log times are sim time (ns), and the server broadcasts the sim time
of each arrival as its clock. Topics: ``TOPICS``.
"""
from __future__ import annotations

import socket
import time
from typing import Callable

import foxglove
import numpy as np
from foxglove.channels import (CameraCalibrationChannel, FrameTransformsChannel, ImageAnnotationsChannel,
                               RawImageChannel, SceneUpdateChannel)
from foxglove.messages import Timestamp
from foxglove.websocket import Capability, WebSocketServer

from mpf.backends import topics as T
from mpf.configio import ConfigError
from mpf.pipeline import PipelineOutput
from mpf.tracker.geometry import odom_to_base
from mpf.types import Command, Pose2D
from sim.backend import Delivery
from sim.runner import Observer
from sim.view.image import calibration, pipeline_annotations, raw_image
from sim.view.scene import SceneBuilder, transforms
from sim.world import World

ANNOTATIONS = "/mpf/annotations"
SCENE = "/mpf/scene"
DISTANCE = "/mpf/distance"
TF = "/tf"
TOPICS = (T.IMAGE, T.CAMERA_INFO, ANNOTATIONS, TF, SCENE, T.REID_STATE, DISTANCE, T.CMD_VEL)
"""Every channel the view serves (docs/view.md describes each)."""


def nanoseconds(t: float) -> int:
    return round(t * 1e9)


class ViewServer:
    """The Foxglove WebSocket server on localhost ``port`` (0: any free one) and its
    channels, in a context of their own; ``stop`` frees the port."""

    def __init__(self, port: int):
        self.context = foxglove.Context()
        try:
            self.server: WebSocketServer = foxglove.start_server(
                name="mpf", host="127.0.0.1", port=port, capabilities=[Capability.Time], context=self.context)
        except RuntimeError as exc:
            raise ConfigError("--view", "", f"cannot serve on port {port}: {exc}") from None
        self.port = self.server.port
        ctx = self.context
        self.image = RawImageChannel(T.IMAGE, context=ctx)
        self.calibration = CameraCalibrationChannel(T.CAMERA_INFO, context=ctx)
        self.annotations = ImageAnnotationsChannel(ANNOTATIONS, context=ctx)
        self.tf = FrameTransformsChannel(TF, context=ctx)
        self.scene = SceneUpdateChannel(SCENE, context=ctx)
        self.reid = foxglove.Channel(T.REID_STATE, context=ctx)
        self.distance = foxglove.Channel(DISTANCE, context=ctx)
        self.command = foxglove.Channel(T.CMD_VEL, context=ctx)

    def stop(self, timeout: float = 2.0) -> None:
        """Stop serving; returns once the port can be bound again (the SDK closes the
        listening socket on its own thread, ~10 ms later), or after ``timeout`` s."""
        self.server.stop()
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with socket.socket() as probe:
                try:
                    probe.bind(("127.0.0.1", self.port))
                    return
                except OSError:
                    pass
            time.sleep(0.005)


def reid_message(output: PipelineOutput | None) -> dict:
    """JSON of the Re-ID state: state, target track id and score, score per track id."""
    reid = output.reid if output is not None else None
    if reid is None:
        return {"state": None, "target_id": None, "target_score": None, "scores": {}}
    return {"state": reid.state.value, "target_id": reid.target_id, "target_score": reid.target_score,
            "scores": {str(k): v for k, v in reid.scores.items()}}


def distance_message(delivery: Delivery, output: PipelineOutput | None, target_index: int,
                     follow_distance: float) -> dict:
    """JSON of the distances (m) from base_link to the target at the capture: true,
    the pipeline's estimate (None without one), ``error`` = true - follow distance and
    ``estimate_error`` = estimate - true."""
    frame, capture = delivery
    person = capture.people[target_index].pose
    true = float(np.hypot(*odom_to_base(np.array([person.x, person.y]), capture.robot_pose)[0]))
    estimate = None
    if output is not None and output.target is not None:
        estimate = float(np.hypot(*odom_to_base(output.target.position, frame.odom.pose)[0]))
    return {"true": true, "estimate": estimate, "error": true - follow_distance,
            "estimate_error": None if estimate is None else estimate - true}


class LiveView(Observer):
    """Serves the episode of ``world`` on ``server``; ``close`` stops the server."""

    def __init__(self, world: World, server: ViewServer):
        self.world, self.server = world, server
        layout = world.layout
        self.scene = SceneBuilder(layout.polygons(), [ob.height for ob in layout.obstacles],
                                  world.robot.footprint_polygon(Pose2D(0.0, 0.0, 0.0)),
                                  world.camera, world.names, world.target_index)

    def on_step(self, world: World, command: Command) -> None:
        """The command in force at each base control step: v (m/s), w (rad/s)."""
        self.server.command.log({"v": command.v, "w": command.w}, log_time=nanoseconds(world.time))

    def on_frame(self, delivery: Delivery, command: Command, output: PipelineOutput | None) -> None:
        frame, capture = delivery
        s, world = self.server, self.world
        t = nanoseconds(frame.stamp)
        stamp = Timestamp.from_epoch_secs(frame.stamp)
        s.server.broadcast_time(nanoseconds(world.time))
        s.tf.log(transforms(capture, world.camera, stamp), log_time=t)
        s.image.log(raw_image(frame.image, stamp, T.OPTICAL_FRAME), log_time=t)
        s.calibration.log(calibration(world.camera.intrinsics, stamp, T.OPTICAL_FRAME), log_time=t)
        s.annotations.log(pipeline_annotations(output, stamp), log_time=t)
        s.scene.log(self.scene.update(capture, output, stamp), log_time=t)
        s.reid.log(reid_message(output), log_time=t)
        s.distance.log(distance_message(delivery, output, world.target_index, world.scenario.follow.distance),
                       log_time=t)

    def close(self) -> None:
        self.server.stop()


def watcher(port: int) -> Callable[[World], LiveView]:
    """The maker of an episode's view (``run_episode`` calls it with the world): it
    starts the server on ``port`` and prints the address to open in Foxglove."""

    def watch(world: World) -> LiveView:
        server = ViewServer(port)
        print(f"live view: ws://localhost:{server.port} (Foxglove: Open connection)", flush=True)
        return LiveView(world, server)

    return watch
