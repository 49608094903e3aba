"""One closed-loop episode: scenario -> world -> follower -> logs, metrics, video."""
from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from mpf.configio import ConfigError
from mpf.logio import CsvLog, write_json_atomic
from sim.backend import Capture, SimRobot
from sim.metrics import FollowMetrics
from sim.oracle import OracleFollower, world_to_base
from sim.scenario import load_scenario, resolve_scenario
from sim.video import Mp4Writer, TopDown, draw_box, draw_text, inset, person_colour
from sim.world import World

RUN_FILES = ("metrics.json", "groundtruth.csv", "video.mp4")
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


def prepare_output(out: Path, overwrite: bool) -> None:
    """Create ``out``; refuse (or with ``overwrite`` remove) a previous run's files."""
    previous = [f for f in RUN_FILES if (out / f).exists()]
    if previous and not overwrite:
        raise ConfigError(str(out), "", f"holds a previous run ({', '.join(previous)}); "
                          "use --overwrite or another --out")
    out.mkdir(parents=True, exist_ok=True)
    for name in previous:
        (out / name).unlink()


class VideoOverlay:
    """Draws ground-truth boxes, ids and the top-down inset onto delivered frames."""

    def __init__(self, world: World, path: Path):
        cam = world.scenario.camera
        self.world = world
        self.writer = Mp4Writer(path, cam.fps, cam.resolution)
        self.topdown = TopDown(world.layout.polygons())

    def write(self, c: Capture) -> None:
        image = c.image.copy()
        world = self.world
        people = [(np.array([p.pose.x, p.pose.y]), 0.25, person_colour(i), i == world.target_index)
                  for i, p in enumerate(c.people)]
        inset(image, self.topdown.draw(np.array([c.robot_pose.x, c.robot_pose.y]), c.robot_pose.yaw,
                                       world.robot.footprint_polygon(c.robot_pose), people))
        for i, (name, person) in enumerate(zip(world.names, c.people)):
            if person.view.box is not None:
                tag = "target " if i == world.target_index else ""
                draw_box(image, person.view.box, person_colour(i),
                         f"{tag}{i}:{name} {person.view.visible_fraction:.2f}")
        draw_text(image, [f"t {c.stamp:6.2f} s  frame {c.seq}{'' if c.delivered else ' DROPPED'}",
                          f"cmd v {c.command_sent.v:+.2f} w {c.command_sent.w:+.2f}"])
        self.writer.write(image)

    def close(self) -> None:
        self.writer.close()


def run_episode(scenario_name: str, out: Path, seconds: float | None = None, seed: int = 0,
                video: bool = False, overwrite: bool = False, progress: bool = True) -> dict:
    """Run the oracle follower on a scenario; returns the metrics written to metrics.json."""
    scenario, source = load_scenario(scenario_name)
    duration = scenario.duration if seconds is None else seconds
    if not (math.isfinite(duration) and duration > 0):
        raise ConfigError("--seconds", "", f"{seconds!r} is not allowed; need a positive number")
    world = World(resolve_scenario(scenario, seed), source, seed)
    prepare_output(out, overwrite)
    metrics = FollowMetrics(follow_distance=scenario.follow.distance)

    def on_tick(w: World) -> None:
        pose, _, _ = w.robot.ground_truth()
        metrics.on_tick(np.array([pose.x, pose.y]), w.people_xy(), *w.touching())

    robot = SimRobot(world, seed, duration, on_tick)
    follower = OracleFollower(world)
    overlay = VideoOverlay(world, out / "video.mp4") if video else None
    bar = tqdm(total=round(duration, 2), unit="sim s", disable=not progress, leave=False, mininterval=0.5,
               bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}<{remaining}]")
    start = time.perf_counter()
    with CsvLog(out / "groundtruth.csv", groundtruth_columns(world.names)) as log:
        try:
            while True:
                frame = robot.next_frame()
                _record(robot, world, log, metrics, overlay)
                if frame is None:
                    break
                robot.send(follower.step())
                bar.update(round(robot.now(), 2) - bar.n)
        finally:
            bar.close()
            robot.close()
            if overlay is not None:
                overlay.close()
    wall = time.perf_counter() - start
    summary = {"scenario": scenario_name, "source": source, "seed": seed, "controller": "oracle",
               "sim_seconds": round(world.time, 3), "wall_seconds": round(wall, 3),
               "real_time_factor": round(world.time / wall, 3) if wall > 0 else None,
               **metrics.summary(), "sim_ms_per_frame": robot.ms_per_frame(),
               "mujoco_warnings": world.warnings(),
               "rejected_commands": world.robot.rejected_commands}
    write_json_atomic(out / "metrics.json", summary)
    return summary


def _record(robot: SimRobot, world: World, log: CsvLog, metrics: FollowMetrics,
            overlay: VideoOverlay | None) -> None:
    for capture in robot.drain_captures():
        log.write(groundtruth_row(capture, world.names))
        target = capture.people[world.target_index]
        rel = world_to_base(capture.robot_pose, np.array([target.pose.x, target.pose.y]))
        metrics.on_frame(rel, target.view.box is not None, capture.delivered)
        if overlay is not None and capture.delivered:
            overlay.write(capture)


def print_metrics(summary: dict) -> None:
    keys = ("scenario", "seed", "sim_seconds", "wall_seconds", "real_time_factor", "frames",
            "collisions", "obstacle_contacts", "min_person_distance_m", "mean_follow_distance_error_m",
            "following_rate", "target_visible_ratio")
    width = max(len(k) for k in keys)
    for key in keys:
        print(f"{key:<{width}}  {summary.get(key)}")


def run_command(args: argparse.Namespace) -> int:
    out = Path(args.out)
    summary = run_episode(args.scenario, out, args.seconds, args.seed, args.video,
                          args.overwrite, progress=not args.quiet)
    print_metrics(summary)
    print(f"wrote {out}/metrics.json, {out}/groundtruth.csv" + (f", {out}/video.mp4" if args.video else ""))
    return 0
