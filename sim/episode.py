"""One closed-loop episode: scenario -> world -> follower -> logs, metrics, video.

The logs (groundtruth.csv, frames.csv) and metrics.json depend only on the scenario, the
seed and the configuration: two runs give the same bytes. Wall-clock figures go to
timing.csv (per frame) and timing.json (per run) beside them.
"""
from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path
from typing import Callable, NamedTuple

import numpy as np

from mpf.backends.ros.config import RobotNodeConfig
from mpf.configio import ConfigError
from mpf.controller.follow import FollowConfig
from mpf.follow_loop import FollowLoop
from mpf.logio import write_json_atomic
from mpf.pipeline import PipelineConfig, build_pipeline
from mpf.types import Detection, Pose2D
from sim.backend import Capture
from sim.detector import OracleDetector
from sim.followers import OracleFollower
from sim.metrics import BODY_RADIUS, FollowMetrics, SafetyMetrics
from sim.observers import FollowScoring, GroundTruthLog, PipelineLog, Progress, SafetyScoring, VideoOverlay
from sim.pipeline_eval import PipelineMetrics, StageTiming
from sim.plot import write_plot
from sim.runner import Episode, Observer, no_detections
from sim.scenario import Scenario, load_scenario, resolve_scenario
from sim.world import World

RUN_FILES = ("metrics.json", "timing.json", "groundtruth.csv", "frames.csv", "timing.csv", "video.mp4", "plot.png")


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


class EpisodeSummary(NamedTuple):
    """What an episode wrote: ``metrics`` (metrics.json, deterministic) and ``timing``
    (timing.json: wall_seconds of the episode with its observers, not of the plot.png
    drawn after it; real_time_factor, sim_ms_per_frame and, for pipeline runs, the
    stages' mean ms_per_frame)."""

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


def sim_follow_loop(world: World, seed: int, pipeline: PipelineConfig | None, robot: RobotNodeConfig
                    ) -> tuple[FollowLoop, Callable[[Capture], list[Detection]]]:
    """The follow loop of an episode (the oracle, or ``pipeline`` with its controller's
    distance set to the scenario's) within the robot's limits, and its detector."""
    scenario = world.scenario
    if pipeline is None:
        # true positions: no width over-read for the caps to allow for
        oracle = FollowConfig(distance=scenario.follow.distance, others_range_margin=0.0)
        return FollowLoop(OracleFollower(world, oracle, robot.safety),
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
                robot_config: RobotNodeConfig = RobotNodeConfig(),
                watch: Callable[[World], Observer] | None = None) -> EpisodeSummary:
    """Run the oracle follower, or ``pipeline`` when given, on a scenario (with
    ``scenario_overlay`` merged in, e.g. a fault) through the follow loop of the robot
    node configured by ``robot_config`` (its tick rate and safety limits); returns what
    metrics.json and timing.json hold. All validation happens before ``out`` is touched.
    ``watch`` makes one more observer from the world (the live view, ``sim.view.live``)."""
    scenario, source, duration, world = prepare_world(scenario_name, seconds, seed, scenario_overlay, overlay_name)
    metrics = FollowMetrics(follow_distance=scenario.follow.distance, names=tuple(world.names))
    half_width = float(np.abs(world.robot.footprint_polygon(Pose2D(0.0, 0.0, 0.0))[:, 1]).max()) + BODY_RADIUS
    loop, detect = sim_follow_loop(world, seed, pipeline, robot_config)  # loads weights: bad files fail here
    episode = Episode(world, seed, duration, robot_config.rate, loop, detect, scenario.follow.start_after)
    # a burst that would begin after the end (the run cut short by --seconds) is not scored
    safety = SafetyMetrics(half_width, [w for w in episode.robot.blackouts if w[0] < duration])
    scoring = PipelineMetrics(world.target_index, scenario.detector, scenario.camera.resolution[1])
    stage_timing = StageTiming()
    prepare_output(out, overwrite)
    observers = [GroundTruthLog(out / "groundtruth.csv", world.names), FollowScoring(metrics, world.target_index),
                 SafetyScoring(safety, world)]
    if pipeline is not None:
        observers.append(PipelineLog(out, world, scoring, stage_timing, 1.0 / scenario.camera.fps))
    if video:
        observers.append(VideoOverlay(world, out / "video.mp4"))
    if watch is not None:
        observers.append(watch(world))
    start = time.perf_counter()
    episode.run(observers + [Progress(world, duration, progress)])
    wall = time.perf_counter() - start  # the episode; the plot below is drawn once, after it
    write_plot(out, world, metrics.contacts, pipeline is not None, scenario.detector.min_visible_fraction)
    summary = {"scenario": scenario_name, "source": source, "seed": seed,
               "controller": "oracle" if pipeline is None else "pipeline",
               "pipeline": pipeline_name, "sim_seconds": round(world.time, 3),
               **metrics.summary(), **safety.summary(),
               **(scoring.summary() if pipeline is not None else {}),
               "mujoco_warnings": world.warnings(), "rejected_commands": world.robot.rejected_commands}
    timing = {**wall_timing(world.time, wall), "sim_ms_per_frame": episode.robot.ms_per_frame(),
              **(stage_timing.summary() if pipeline is not None else {})}
    write_json_atomic(out / "metrics.json", summary)
    write_json_atomic(out / "timing.json", timing)
    return EpisodeSummary(summary, timing)


def wall_timing(sim_seconds: float, wall: float) -> dict:
    """timing.json's wall_seconds and real_time_factor (sim s per wall s) of a run."""
    return {"wall_seconds": round(wall, 3),
            "real_time_factor": round(sim_seconds / wall, 3) if wall > 0 else None}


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
