"""One closed-loop episode: scenario -> world -> follower -> logs, metrics, video.

The logs (groundtruth.csv, frames.csv) and metrics.json depend only on the scenario, the
seed and the configuration: two runs give the same bytes. Wall-clock figures go to
timing.csv (per frame) and timing.json (per run) beside them.
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import time
from pathlib import Path
from typing import Callable, Iterator, NamedTuple

import numpy as np
from tqdm import tqdm

from mpf.backends.ros.config import RobotNodeConfig
from mpf.configio import ConfigError
from mpf.controller.follow import FollowConfig
from mpf.follow_loop import FollowLoop
from mpf.logio import CsvLog, write_json_atomic
from mpf.pipeline import PipelineConfig, PipelineOutput, build_pipeline
from mpf.tracker.geometry import odom_to_base
from mpf.types import Command, Detection, Frame, Pose2D
from mpf.video import draw_pipeline
from sim.backend import TICK, Capture, Delivery, SimRobot
from sim.detector import OracleDetector
from sim.followers import OracleFollower
from sim.metrics import BODY_RADIUS, FollowMetrics, SafetyMetrics
from sim.pipeline_eval import FRAME_COLUMNS, TIMING_COLUMNS, PipelineMetrics, StageTiming, frame_row, timing_row
from sim.scenario import Scenario, load_scenario, resolve_scenario
from sim.video import Mp4Writer, TopDown, draw_box, draw_text, inset, person_colour
from sim.world import World

RUN_FILES = ("metrics.json", "timing.json", "groundtruth.csv", "frames.csv", "timing.csv", "video.mp4")
PERSON_FIELDS = ("x", "y", "yaw", "vx", "vy", "u_tl", "v_tl", "u_br", "v_br", "visible_fraction")
ROBOT_FIELDS = ("t", "frame", "delivered", "robot_x", "robot_y", "robot_yaw", "robot_v", "robot_w",
                "odom_x", "odom_y", "odom_yaw", "cmd_v", "cmd_w", "applied_v", "applied_w")


def groundtruth_columns(names: list[str]) -> list[str]:
    """Header of groundtruth.csv: robot columns, then ``<name>.<field>`` per person."""
    return list(ROBOT_FIELDS) + [f"{n}.{f}" for n in names for f in PERSON_FIELDS]


def groundtruth_row(c: Capture, names: list[str]) -> dict:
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


def prepare_output(out: Path, overwrite: bool, files: tuple[str, ...] = RUN_FILES) -> None:
    """Create ``out``; refuse (or with ``overwrite`` remove) a previous run's ``files``,
    including the temporary file of a summary whose atomic write was cut short."""
    previous = [f for f in files if (out / f).exists()] + sorted(
        p.name for f in files for p in out.glob(f"{f}.*.tmp"))
    if previous and not overwrite:
        raise ConfigError(str(out), "", f"holds a previous run ({', '.join(previous)}); "
                          "use --overwrite or another --out")
    out.mkdir(parents=True, exist_ok=True)
    for name in previous:
        (out / name).unlink()


class VideoOverlay:
    """Draws ground truth, the pipeline's tracks and target, and a top-down inset onto
    each delivered frame."""

    def __init__(self, world: World, path: Path):
        cam = world.scenario.camera
        self.world = world
        self.writer = Mp4Writer(path, cam.fps, cam.resolution)
        self.topdown = TopDown(world.layout.polygons())

    def write(self, frame: Frame, capture: Capture, command: Command, out: PipelineOutput | None) -> None:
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
        if out is not None:
            draw_pipeline(image, out)
            state = out.reid.state.value if out.reid is not None else "-"
            lines.append(f"{state}" + (f"  skipped: {out.skipped}" if out.skipped else ""))
        draw_text(image, lines)
        self.writer.write(image)

    def close(self) -> None:
        self.writer.close()


class EpisodeSummary(NamedTuple):
    """What an episode wrote: ``metrics`` (metrics.json, deterministic) and ``timing``
    (timing.json: wall_seconds, real_time_factor, sim_ms_per_frame and, for pipeline
    runs, the stages' mean ms_per_frame)."""

    metrics: dict
    timing: dict


def prepare_world(scenario_name: str, seconds: float | None, seed: int, overlay: dict | None = None,
                  overlay_name: str = "overlay") -> tuple[Scenario, str, float, World]:
    """The scenario (as loaded, ``overlay`` merged in), its source, the episode's
    duration (s) and its world for ``seed``."""
    scenario, source = load_scenario(scenario_name, overlay, overlay_name)
    duration = scenario.duration if seconds is None else seconds
    if not (math.isfinite(duration) and duration > 0):
        raise ConfigError("--seconds", "", f"{seconds!r} is not allowed; need a positive number")
    return scenario, source, duration, World(resolve_scenario(scenario, seed), source, seed)


def sim_progress(duration: float, enabled: bool) -> tqdm:
    """A progress bar over sim seconds."""
    return tqdm(total=round(duration, 2), unit="sim s", disable=not enabled, leave=False, mininterval=0.5,
                bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}<{remaining}]")


def no_detections(capture: Capture) -> list[Detection]:
    """The detector of a follower that reads ground truth (the oracle): none."""
    return []


def closed_loop(robot: SimRobot, loop: FollowLoop, detect: Callable[[Capture], list[Detection]],
                start_after: float, on_send: Callable[[float, Command], None] | None = None
                ) -> Iterator[tuple[list[Capture], Delivery | None, Command | None, PipelineOutput | None]]:
    """Drive the follow loop ``loop`` on ``robot`` to the end, as the robot node does.

    At every event the loop receives the latest wheel odometry; at each frame arrival
    it takes the frame with ``detect(capture)``'s detections, and at each arrival and
    each of the robot's ``TICK`` (the node's rate) ``loop.tick`` gives the command the
    robot is sent (``on_send(t, command)`` sees it). The loop is paused before
    ``start_after`` (s). Yields, per delivered frame, the captures recorded since the
    previous one, the delivery, the command sent and what the follower produced; last,
    the remaining captures and None for the rest.
    """
    loop.on_pause(start_after > 0.0)
    captures: list[Capture] = []
    while True:
        event = robot.next_event()
        captures += robot.drain_captures()
        if event is None:
            yield captures, None, None, None
            return
        now = robot.now()
        if loop.paused and now >= start_after:
            loop.on_pause(False)
        loop.on_odometry(robot.odometry(), now)
        produced = None
        if event is not TICK:
            start = time.perf_counter()
            detections = detect(event.capture)
            produced = loop.on_frame(event.frame, detections, now, 1000.0 * (time.perf_counter() - start))
        command, _ = loop.tick(now)
        robot.send(command)
        if on_send is not None:
            on_send(now, command)
        if event is not TICK:
            yield captures, event, command, produced
            captures = []


def sim_follow_loop(world: World, seed: int, pipeline: PipelineConfig | None, robot: RobotNodeConfig
                    ) -> tuple[FollowLoop, Callable[[Capture], list[Detection]]]:
    """The follow loop of an episode (the oracle, or ``pipeline`` with its controller's
    distance set to the scenario's) within the robot's limits, and its detector."""
    scenario = world.scenario
    if pipeline is None:
        return FollowLoop(OracleFollower(world, FollowConfig(distance=scenario.follow.distance), robot.safety),
                          robot.safety), no_detections
    pipeline = dataclasses.replace(pipeline, controller=dataclasses.replace(
        pipeline.controller, distance=scenario.follow.distance))
    detector = OracleDetector(scenario.detector, np.random.default_rng([seed, 0xDE7]))
    follower = build_pipeline(pipeline, np.random.default_rng([seed, 0x9E1D]), robot.safety)
    return FollowLoop(follower, robot.safety), lambda capture: detector.detect(capture.truth)


def run_episode(scenario_name: str, out: Path, seconds: float | None = None, seed: int = 0,
                video: bool = False, overwrite: bool = False, progress: bool = True,
                pipeline: PipelineConfig | None = None, pipeline_name: str | None = None,
                scenario_overlay: dict | None = None, overlay_name: str = "overlay",
                robot_config: RobotNodeConfig = RobotNodeConfig()) -> EpisodeSummary:
    """Run the oracle follower, or ``pipeline`` when given, on a scenario (with
    ``scenario_overlay`` merged in, e.g. a fault) through the follow loop of the robot
    node configured by ``robot_config`` (its tick rate and safety limits); returns what
    metrics.json and timing.json hold. All validation happens before ``out`` is touched."""
    scenario, source, duration, world = prepare_world(scenario_name, seconds, seed, scenario_overlay, overlay_name)
    metrics = FollowMetrics(follow_distance=scenario.follow.distance, names=tuple(world.names))
    half_width = float(np.abs(world.robot.footprint_polygon(Pose2D(0.0, 0.0, 0.0))[:, 1]).max()) + BODY_RADIUS

    def on_tick(w: World) -> None:
        metrics.on_tick(w, robot.last_sent)
        safety.on_tick(w.robot.ground_truth()[0], w.people_xy(), robot.last_sent)

    robot = SimRobot(world, seed, duration, on_tick, robot_config.rate)
    safety = SafetyMetrics(half_width, robot.blackouts)
    loop, detect = sim_follow_loop(world, seed, pipeline, robot_config)  # loads weights: bad files fail here
    prepare_output(out, overwrite)
    scoring = PipelineMetrics(world.target_index, scenario.detector, scenario.camera.resolution[1])
    overlay = VideoOverlay(world, out / "video.mp4") if video else None
    stage_timing = StageTiming()
    frames_log = CsvLog(out / "frames.csv", FRAME_COLUMNS) if pipeline is not None else None
    timing_log = CsvLog(out / "timing.csv", TIMING_COLUMNS) if pipeline is not None else None
    bar = sim_progress(duration, progress)
    start = time.perf_counter()
    with CsvLog(out / "groundtruth.csv", groundtruth_columns(world.names)) as log:
        try:
            for recorded, delivery, command, produced in closed_loop(robot, loop, detect, scenario.follow.start_after,
                                                                     safety.on_send):
                for capture in recorded:
                    log.write(groundtruth_row(capture, world.names))
                    _score_capture(world, metrics, capture)
                if delivery is None:
                    break
                frame, capture = delivery
                safety.on_arrival(frame.stamp, robot.now())
                if produced is not None:
                    produced = dataclasses.replace(produced, command=command)  # log what was sent
                    identity = scoring.on_frame(produced, capture.truth.views, frame.odom.pose,
                                                capture.robot_pose, np.array([[p.pose.x, p.pose.y] for p in capture.people]),
                                                1.0 / scenario.camera.fps)
                    frames_log.write(frame_row(produced, robot.now(),
                                               world.names[identity] if identity is not None else None))
                    timing_log.write(timing_row(produced))
                    stage_timing.on_frame(produced)
                if overlay is not None:
                    overlay.write(frame, capture, command, produced)
                bar.update(round(robot.now(), 2) - bar.n)
        finally:
            bar.close()
            robot.close()
            for closable in (overlay, frames_log, timing_log):
                if closable is not None:
                    closable.close()
    wall = time.perf_counter() - start
    summary = {"scenario": scenario_name, "source": source, "seed": seed,
               "controller": "oracle" if pipeline is None else "pipeline",
               "pipeline": pipeline_name, "sim_seconds": round(world.time, 3),
               **metrics.summary(), **safety.summary(),
               **(scoring.summary() if pipeline is not None else {}),
               "mujoco_warnings": world.warnings(), "rejected_commands": world.robot.rejected_commands}
    timing = {**wall_timing(world.time, wall), "sim_ms_per_frame": robot.ms_per_frame(),
              **(stage_timing.summary() if pipeline is not None else {})}
    write_json_atomic(out / "metrics.json", summary)
    write_json_atomic(out / "timing.json", timing)
    return EpisodeSummary(summary, timing)


def wall_timing(sim_seconds: float, wall: float) -> dict:
    """timing.json's wall_seconds and real_time_factor (sim s per wall s) of a run."""
    return {"wall_seconds": round(wall, 3),
            "real_time_factor": round(sim_seconds / wall, 3) if wall > 0 else None}


def _score_capture(world: World, metrics: FollowMetrics, capture: Capture) -> None:
    target = capture.people[world.target_index]
    rel = odom_to_base(np.array([target.pose.x, target.pose.y]), capture.robot_pose)[0]
    metrics.on_frame(rel, target.view.box is not None, capture.delivered)


SUMMARY_KEYS = ("scenario", "pipeline", "seed", "sim_seconds", "wall_seconds", "real_time_factor",
                "frames", "collisions", "obstacle_contacts", "min_person_distance_m", "approach_violations",
                "blackout_stop_latency_s",
                "mean_follow_distance_error_m", "following_rate", "target_visible_ratio",
                "target_correct_ratio", "wrong_person_seconds", "target_lost_seconds", "id_switches",
                "box_center_error_px_median", "distance_error_m_median", "ms_per_frame")


def print_metrics(summary: dict) -> None:
    """The SUMMARY_KEYS of ``summary`` (metrics and timing merged), one per line."""
    keys = [k for k in SUMMARY_KEYS if k in summary and summary[k] is not None]
    width = max(len(k) for k in keys)
    for key in keys:
        value = summary[key]
        if isinstance(value, dict):
            value = ", ".join(f"{k} {v}" for k, v in value.items())
        print(f"{key:<{width}}  {value}")


def run_command(args: argparse.Namespace) -> int:
    from mpf.variants import load_pipeline_config

    out = Path(args.out)
    pipeline = None
    if args.pipeline is not None or args.config is not None:
        pipeline = load_pipeline_config(args.pipeline or "WIDTH_GRR", args.config)
    metrics, timing = run_episode(args.scenario, out, args.seconds, args.seed, args.video, args.overwrite,
                                  progress=not args.quiet, pipeline=pipeline,
                                  pipeline_name=(args.pipeline or "WIDTH_GRR") if pipeline is not None else None)
    print_metrics({**metrics, **timing})
    written = ["metrics.json", "timing.json", "groundtruth.csv"] + (
        ["frames.csv", "timing.csv"] if pipeline else []) + (["video.mp4"] if args.video else [])
    print("wrote " + ", ".join(f"{out}/{name}" for name in written))
    return 0
