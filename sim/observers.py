"""Observers of a simulated episode (``sim.runner.Observer``): logs, scores, video and
the progress bar of ``mpf run`` (some also of ``mpf sim-ros`` and ``mpf record``).

Each has one job and its parts passed in; the logs append and flush per row
(``mpf.logio.CsvLog``), so a killed run leaves every completed row readable.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from tqdm import tqdm

from mpf.logio import CsvLog
from mpf.pipeline import PipelineOutput
from mpf.tracker.geometry import odom_to_base
from mpf.types import Command
from mpf.video import draw_pipeline
from sim.backend import Capture, Delivery
from sim.metrics import FollowMetrics, SafetyMetrics
from sim.pipeline_eval import FRAME_COLUMNS, TIMING_COLUMNS, PipelineMetrics, StageTiming, frame_row, timing_row
from sim.runner import Observer
from sim.video import Mp4Writer, TopDown, draw_box, draw_text, inset, person_colour
from sim.world import World

PERSON_FIELDS = ("x", "y", "yaw", "vx", "vy", "u_tl", "v_tl", "u_br", "v_br", "visible_fraction")
ROBOT_FIELDS = ("t", "frame", "delivered", "robot_x", "robot_y", "robot_yaw", "robot_v", "robot_w",
                "odom_x", "odom_y", "odom_yaw", "cmd_v", "cmd_w", "applied_v", "applied_w")


def groundtruth_columns(names: list[str]) -> list[str]:
    """Header of groundtruth.csv: robot columns, then ``<name>.<field>`` per person."""
    return list(ROBOT_FIELDS) + [f"{n}.{f}" for n in names for f in PERSON_FIELDS]


def groundtruth_row(c: Capture, names: list[str]) -> dict:
    """One capture's groundtruth.csv row (empty box cells: not visible)."""
    row = {"t": c.stamp, "frame": c.seq, "delivered": c.delivered,
           "robot_x": c.robot_pose.x, "robot_y": c.robot_pose.y, "robot_yaw": c.robot_pose.yaw,
           "robot_v": c.robot_v, "robot_w": c.robot_w,
           "odom_x": c.odom.pose.x, "odom_y": c.odom.pose.y, "odom_yaw": c.odom.pose.yaw,
           "cmd_v": c.command_sent.v, "cmd_w": c.command_sent.w,
           "applied_v": c.command_applied.v, "applied_w": c.command_applied.w}
    for name, person in zip(names, c.people):
        row.update({f"{name}.x": person.pose.x, f"{name}.y": person.pose.y,
                    f"{name}.yaw": person.pose.yaw, f"{name}.vx": float(person.velocity[0]),
                    f"{name}.vy": float(person.velocity[1])})
        if person.view.box is not None:
            for key, value in zip(("u_tl", "v_tl", "u_br", "v_br"), person.view.box):
                row[f"{name}.{key}"] = float(value)
            row[f"{name}.visible_fraction"] = person.view.visible_fraction
    return row


class GroundTruthLog(Observer):
    """groundtruth.csv at ``path``: one row per capture of the people ``names``."""

    def __init__(self, path: Path, names: list[str]):
        self.names = names
        self.log = CsvLog(path, groundtruth_columns(names))

    def on_capture(self, capture: Capture) -> None:
        self.log.write(groundtruth_row(capture, self.names))

    def close(self) -> None:
        self.log.close()


class FollowScoring(Observer):
    """Feeds ``metrics`` (``sim.metrics.FollowMetrics``): every control step, and every
    capture with the target (person ``target_index``) seen from the true base_link."""

    def __init__(self, metrics: FollowMetrics, target_index: int):
        self.metrics, self.target_index = metrics, target_index

    def on_step(self, world: World, command: Command) -> None:
        self.metrics.on_tick(world, command)

    def on_capture(self, capture: Capture) -> None:
        target = capture.people[self.target_index]
        rel = odom_to_base(np.array([target.pose.x, target.pose.y]), capture.robot_pose)[0]
        self.metrics.on_frame(rel, target.view.box is not None, capture.delivered)


class SafetyScoring(Observer):
    """Feeds ``safety`` (``sim.metrics.SafetyMetrics``): the command in force against the
    people at each step, each command sent, each frame's arrival (``world``'s time)."""

    def __init__(self, safety: SafetyMetrics, world: World):
        self.safety, self.world = safety, world

    def on_step(self, world: World, command: Command) -> None:
        self.safety.on_tick(world.robot.ground_truth()[0], world.people_xy(), command)

    def on_send(self, t: float, command: Command) -> None:
        self.safety.on_send(t, command)

    def on_frame(self, delivery: Delivery, command: Command, output: PipelineOutput | None) -> None:
        self.safety.on_arrival(delivery.frame.stamp, self.world.time)


class PipelineLog(Observer):
    """frames.csv and timing.csv in ``out``, the pipeline's scores (``scoring``,
    identity by the people's ``names``) and its stage timing, per pipeline output;
    ``frame_dt``: the camera's frame period (s)."""

    def __init__(self, out: Path, world: World, scoring: PipelineMetrics, timing: StageTiming, frame_dt: float):
        self.world, self.scoring, self.timing, self.frame_dt = world, scoring, timing, frame_dt
        self.frames = CsvLog(out / "frames.csv", FRAME_COLUMNS)
        self.timing_log = CsvLog(out / "timing.csv", TIMING_COLUMNS)

    def on_frame(self, delivery: Delivery, command: Command, output: PipelineOutput | None) -> None:
        if output is None:
            return
        frame, capture = delivery
        identity = self.scoring.on_frame(output, capture.truth.views, frame.odom.pose, capture.robot_pose,
                                         np.array([[p.pose.x, p.pose.y] for p in capture.people]), self.frame_dt)
        self.frames.write(frame_row(output, self.world.time,
                                    self.world.names[identity] if identity is not None else None))
        self.timing_log.write(timing_row(output))
        self.timing.on_frame(output)

    def close(self) -> None:
        self.frames.close()
        self.timing_log.close()


class VideoOverlay(Observer):
    """video.mp4 at ``path``: each delivered frame with ground truth, the pipeline's
    tracks and target, and a top-down inset."""

    def __init__(self, world: World, path: Path):
        cam = world.scenario.camera
        self.world = world
        self.writer = Mp4Writer(path, cam.fps, cam.resolution)
        self.topdown = TopDown(world.layout.polygons())

    def on_frame(self, delivery: Delivery, command: Command, output: PipelineOutput | None) -> None:
        frame, capture = delivery
        image = frame.image.copy()
        world = self.world
        people = [(np.array([p.pose.x, p.pose.y]), 0.25, person_colour(i), i == world.target_index)
                  for i, p in enumerate(capture.people)]
        inset(image, self.topdown.draw(np.array([capture.robot_pose.x, capture.robot_pose.y]),
                                       capture.robot_pose.yaw, world.robot.footprint_polygon(capture.robot_pose),
                                       people))
        for i, (name, person) in enumerate(zip(world.names, capture.people)):
            if person.view.box is not None:
                tag = "true target " if i == world.target_index else ""
                draw_box(image, person.view.box, person_colour(i),
                         f"{tag}{name} {person.view.visible_fraction:.2f}", thickness=1)
        lines = [f"t {frame.stamp:6.2f} s  frame {frame.seq}",
                 f"cmd v {command.v:+.2f} w {command.w:+.2f}"]
        if output is not None:
            draw_pipeline(image, output)
            state = output.reid.state.value if output.reid is not None else "-"
            lines.append(f"{state}" + (f"  skipped: {output.skipped}" if output.skipped else ""))
        draw_text(image, lines)
        self.writer.write(image)

    def close(self) -> None:
        self.writer.close()


class Progress(Observer):
    """A progress bar over the ``duration`` sim seconds of ``world``, updated per frame."""

    def __init__(self, world: World, duration: float, enabled: bool):
        self.world = world
        self.bar = tqdm(total=round(duration, 2), unit="sim s", disable=not enabled, leave=False, mininterval=0.5,
                        bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}<{remaining}]")

    def on_frame(self, delivery: Delivery, command: Command, output: PipelineOutput | None) -> None:
        self.bar.update(round(self.world.time, 2) - self.bar.n)

    def close(self) -> None:
        self.bar.close()
