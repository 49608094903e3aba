"""`mpf bench sim` (physics rate, render cost, real-time factor of the simulator) and
`mpf bench pipeline` (per-stage cost of the MPF pipeline in closed loop).

Figures are medians of repeated measurements in one run; the real-time factor is
measured in child processes pinned to one core (1 render thread) and to two cores.
Machines differ about 3x, so each loop's wall time per frame is also given as a multiple
of the bare RGB render of the same camera measured in the same run (the floor of a
camera simulator). Both functions return their figures (JSON-able) as well.
"""
from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from mpf.pipeline import STAGES
from mpf.types import Command
from sim.camera import Renderer
from sim.scenario import load_scenario, resolve_scenario
from sim.world import World


def physics_steps_per_second(world: World, steps: int = 5000) -> float:
    world.robot.command(Command(0.5, 0.3), world.time)
    start = time.perf_counter()
    for _ in range(steps // 10):
        world.robot.control_step(world.time)
        world.step(10)
    return steps / (time.perf_counter() - start)


def render_ms(world: World, repeats: int = 40) -> tuple[float, float]:
    """Median ms of one RGB and of one segmentation render of the robot camera."""
    renderer = Renderer(world.model, world.scenario.camera, world.scenario.arena.lighting.shadows)
    rgb_times, seg_times = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        renderer.render_rgb(world.data)
        t1 = time.perf_counter()
        renderer.render_geom_ids(world.data)
        seg_times.append(time.perf_counter() - t1)
        rgb_times.append(t1 - t0)
    renderer.close()
    return 1000 * float(np.median(rgb_times)), 1000 * float(np.median(seg_times))


def _pinned_env(cores: list[int]) -> dict:
    return dict(os.environ, LP_NUM_THREADS=str(len(cores)), OMP_NUM_THREADS="1")


def _pinned_code(cores: list[int], body: str) -> str:
    return "import os, sys; os.sched_setaffinity(0, %r); %s" % (set(cores), body)


def pinned_episode(scenario: str, seconds: float, cores: list[int],
                   extra: tuple[str, ...] = ()) -> tuple[dict, dict, list[dict]]:
    """Run an episode in a child process pinned to ``cores`` (one render thread per core);
    its metrics.json, its timing.json and, for pipeline runs, its timing.csv rows."""
    with tempfile.TemporaryDirectory() as out:
        args = ["run", scenario, "--seconds", str(seconds), "--out", out, "--quiet", *extra]
        code = _pinned_code(cores, "from mpf.cli import main; sys.exit(main(%r))" % (args,))
        subprocess.run([sys.executable, "-c", code], env=_pinned_env(cores), check=True, stdout=subprocess.DEVNULL)
        stages = Path(out) / "timing.csv"
        rows = list(csv.DictReader(stages.open())) if stages.exists() else []
        return (json.loads((Path(out) / "metrics.json").read_text()),
                json.loads((Path(out) / "timing.json").read_text()), rows)


def pinned_render_ms(scenario: str, cores: list[int]) -> tuple[float, float]:
    """``render_ms`` of the scenario's world (seed 0) in a child process pinned to ``cores``
    with one render thread per core, as ``pinned_episode`` runs the loops: the floor of
    a loop on those cores."""
    code = _pinned_code(cores, "import json; from sim.bench import render_ms; from sim.scenario import "
                        "load_scenario, resolve_scenario; from sim.world import World; s, src = load_scenario(%r); "
                        "print(json.dumps(render_ms(World(resolve_scenario(s, 0), src, 0))))" % scenario)
    done = subprocess.run([sys.executable, "-c", code], env=_pinned_env(cores), check=True,
                          capture_output=True, text=True)
    return tuple(json.loads(done.stdout.strip().splitlines()[-1]))


def loop_figures(metrics: dict, timing: dict, rgb_ms: float) -> dict:
    """Wall ms per captured frame of an episode, that as a multiple of ``rgb_ms`` (x_rgb:
    the bare RGB render on the episode's cores, ``pinned_render_ms``) and of the episode's
    own RGB render per frame (x_rgb_in_loop: the same process and minutes, so less moved
    by other load on the machine than x_rgb)."""
    ms = 1000.0 * timing["wall_seconds"] / max(metrics["frames"], 1)
    in_loop = timing["sim_ms_per_frame"]["render"]
    return {"ms_per_frame": round(ms, 2), "rgb_floor_ms": round(rgb_ms, 2), "x_rgb": round(ms / rgb_ms, 2),
            "rgb_in_loop_ms": round(in_loop, 2), "x_rgb_in_loop": round(ms / in_loop, 2),
            "real_time_factor": timing["real_time_factor"]}


def bench_pipeline(scenario_name: str, variant: str, config: str | None, seconds: float) -> dict:
    """Print and return the per-stage ms/frame of pipeline ``variant`` (with the ``config``
    file, if any) in a closed-loop episode of ``seconds`` sim seconds on one core, and
    the loop's wall time per frame against the RGB render."""
    extra = ("--pipeline", variant) + (("--config", config) if config else ())
    m, timing, rows = pinned_episode(scenario_name, seconds, [0], extra)
    scenario, source = load_scenario(scenario_name)
    print(f"pipeline {variant}{' + ' + config if config else ''} on {scenario_name} "
          f"({len(scenario.people)} people, 640x360), one core, torch and render threads 1, {len(rows)} frames:")
    stages = [f"ms_{s}" for s in STAGES]
    totals = np.array([[float(r[c]) for c in stages] for r in rows if r["ms_detect"]])
    for i, stage in enumerate(STAGES):
        print(f"  {stage:<9} median {np.median(totals[:, i]):7.2f} ms   p90 {np.percentile(totals[:, i], 90):7.2f} ms")
    per_frame = totals.sum(1)
    print(f"  {'total':<9} median {np.median(per_frame):7.2f} ms   p90 {np.percentile(per_frame, 90):7.2f} ms"
          f"   (target <= 15 ms)")
    print(f"  episode real-time factor {timing['real_time_factor']:.2f}, "
          f"target_correct_ratio {m['target_correct_ratio']}")
    rgb, _ = pinned_render_ms(scenario_name, [0])
    features = float(np.median(totals[:, STAGES.index("features")]))
    print(f"  features / RGB render (median of 40, one core, one render thread): {features:.2f} / {rgb:.2f} ms "
          f"= {features / rgb:.2f}x")
    loop = loop_figures(m, timing, rgb)
    print(f"  closed loop, 1 core: {loop['ms_per_frame']:.1f} ms/frame = {loop['x_rgb']:.2f}x the RGB render on its core "
          f"({loop['x_rgb_in_loop']:.2f}x its own, {loop['rgb_in_loop_ms']:.1f} ms)")
    return {"scenario": scenario_name, "variant": variant, "config": config, "frames": len(rows),
            "rgb_render_ms": round(rgb, 2),
            "stage_ms_median": {s: round(float(np.median(totals[:, i])), 3) for i, s in enumerate(STAGES)},
            "features_x_rgb": round(features / rgb, 3), "loop_1_core": loop}


def bench_sim(scenario_name: str, seconds: float) -> dict:
    """Print and return the physics rate, the render cost and the real-time factor and
    wall time per frame (also as a multiple of the RGB render) of oracle episodes of
    ``seconds`` sim seconds pinned to one and to two cores."""
    scenario, source = load_scenario(scenario_name)
    world = World(resolve_scenario(scenario, 0), source, 0)
    cam = scenario.camera
    print(f"scenario {scenario_name}: {cam.resolution[0]}x{cam.resolution[1]} at {cam.fps} Hz, "
          f"{len(scenario.people)} people, {world.model.ngeom} geoms, MUJOCO_GL={os.environ.get('MUJOCO_GL')}")
    rates = [physics_steps_per_second(world) for _ in range(3)]
    print(f"physics: {np.median(rates):,.0f} steps/s (timestep {world.model.opt.timestep} s, "
          f"{np.median(rates) * world.model.opt.timestep:.0f}x real time without rendering)")
    floors = {n: pinned_render_ms(scenario_name, cores) for n, cores in ((1, [0]), (2, [0, 1]))}
    for n, (rgb, seg) in floors.items():
        print(f"render, {n} core{'s' if n > 1 else ''} and render thread{'s' if n > 1 else ''}: "
              f"RGB {rgb:.1f} ms/frame, segmentation {seg:.1f} ms/frame (median of 40)")
    figures = {"scenario": scenario_name, "people": len(scenario.people),
               "physics_steps_per_s": round(float(np.median(rates))), "rgb_render_ms": round(floors[1][0], 2),
               "segmentation_render_ms": round(floors[1][1], 2), "rgb_render_ms_2_cores": round(floors[2][0], 2)}
    runs = (("oracle_1_core", "1 thread, 1 core ", [0]), ("oracle_2_cores", "2 threads, 2 cores", [0, 1]))
    for key, label, cores in runs:
        rgb = floors[len(cores)][0]
        m, timing, _ = pinned_episode(scenario_name, seconds, cores)
        parts = ", ".join(f"{k} {v:.1f}" for k, v in timing["sim_ms_per_frame"].items())
        loop = figures[key] = loop_figures(m, timing, rgb)
        print(f"oracle episode, {label}: real-time factor {timing['real_time_factor']:.2f} "
              f"({m['sim_seconds']:.0f} sim s in {timing['wall_seconds']:.1f} s; ms/frame: {parts}); "
              f"{loop['ms_per_frame']:.1f} ms/frame = {loop['x_rgb']:.2f}x the RGB render on its cores "
              f"({loop['x_rgb_in_loop']:.2f}x its own)")
    return figures
