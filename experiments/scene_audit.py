"""Scenes nobody wrote by hand: random scenario files over the whole schema, each run through
``mpf run`` with the oracle and the pipelines, to find what breaks on scenes the built-in
ones never tried.

A scene draws its arena (type, size, doorways, furniture), 1-14 people (body, size, clothes
or a look-alike of the target at a random similarity, paths of walks, waits, turns and
walks up to the robot, loops, jacket and speed events, ``react``) and the following
distance; ``--extreme`` also draws the robot (camera height and pitch, limits, control
rate), the camera (resolution, rate, latency, effects), the detector's error rates, the
physics step, lighting changes and faults (blackouts, latency, odometry drift, a cut-in),
and a short duration. Every draw is a pure function of ``--seed`` and the scene's index.

Each run must exit 0, or 2 with one line naming the file and field (a scene the loader
refuses); anything else (a traceback) is a defect and is listed with its last line.

    .venv/bin/python -m experiments.scene_audit --scenes 24 --out runs/scene_audit [--extreme]
"""
from __future__ import annotations

import argparse
import json
import random
import subprocess
import sys
from pathlib import Path

import yaml

from mpf.logio import write_json_atomic, write_text_atomic
from sim.humans.config import CLOTH_COLOURS

VARIANTS = ("oracle", "WIDTH_GRR", "HEIGHT_CCF", "WIDTH_CCF")
Bounds = tuple[float, float, float, float]
"""x_lo, x_hi, y_lo, y_hi (m) of the arena's floor, a little inside its walls."""


def _arena(r: random.Random) -> tuple[dict, Bounds]:
    kind = r.choice(["open", "corridor", "room", "lab_corridor"])
    if kind == "open":
        half = r.uniform(6.0, 40.0) / 2
        return {"type": kind, "open": {"size": 2 * half}}, (-half + 0.6, half - 0.6, -half + 0.6, half - 0.6)
    if kind == "room":
        length, width, behind = r.uniform(7.0, 14.0), r.uniform(5.0, 10.0), r.uniform(1.0, 3.0)
        params = {"length": length, "width": width, "start_behind": behind, "furniture": r.random() < 0.5}
        return {"type": kind, "room": params}, (-behind + 0.5, length - behind - 0.5, -width / 2 + 0.5, width / 2 - 0.5)
    length = r.uniform(14.0 if kind == "lab_corridor" else 8.0, 40.0)
    width, behind = r.uniform(1.5, 6.0), r.uniform(0.5, 4.0)
    params = {"length": length, "width": width, "start_behind": behind}
    if kind == "corridor":
        params["pillars"] = []
        params["openings"] = [] if r.random() < 0.5 else [
            {"x": r.uniform(2.0, length - behind - 2.0), "side": r.choice(["left", "right"]),
             "width": r.uniform(0.8, 2.5), "depth": r.uniform(1.0, 5.0)}]
    return {"type": kind, kind: params}, (-behind + 0.5, length - behind - 0.5, -width / 2 + 0.4, width / 2 - 0.4)


def _point(r: random.Random, b: Bounds) -> list[float]:
    return [round(r.uniform(b[0], b[1]), 2), round(r.uniform(b[2], b[3]), 2)]


def _path(r: random.Random, b: Bounds) -> list[dict]:
    steps = []
    for _ in range(r.randint(0, 6)):
        kind = r.random()
        if kind < 0.55:
            steps.append({"to": _point(r, b), "speed": round(r.uniform(0.05, 3.0), 2)})
        elif kind < 0.75:
            steps.append({"wait": round(r.uniform(0.0, 4.0), 2)})
        elif kind < 0.88:
            steps.append({"turn": round(r.uniform(-6.2, 6.2), 2)})
        else:
            steps.append({"approach_robot": round(r.uniform(0.5, 2.0), 2), "speed": round(r.uniform(0.1, 1.5), 2)})
    return steps


def _person(r: random.Random, i: int, b: Bounds) -> dict:
    start = [round(r.uniform(0.8, 4.0), 2), round(r.uniform(-0.5, 0.5), 2)] if i == 0 else _point(r, b)
    person = {"name": f"p{i}", "body": r.choice(["mesh", "cylinder"]), "height": round(r.uniform(1.2, 2.1), 2),
              "shoulder_width": round(r.uniform(0.3, 0.7), 2),
              "start": {"x": start[0], "y": start[1], "yaw": round(r.uniform(-3.1, 3.1), 2)}, "path": _path(r, b)}
    if i > 0 and r.random() < 0.3:
        person.update(like="p0", similarity=round(r.random(), 2))
    else:
        person["appearance"] = {"top": r.choice(CLOTH_COLOURS), "bottom": r.choice(CLOTH_COLOURS),
                                "top_pattern": r.choice(["plain", "stripes", "checks", "logo"]),
                                "hair": r.choice(["short", "long", "none"]),
                                "jacket": r.choice([None, r.choice(CLOTH_COLOURS)]),
                                "bag": r.choice([None, r.choice(CLOTH_COLOURS)])}
        if person["appearance"]["jacket"] and r.random() < 0.3:
            person["events"] = [{"at": round(r.uniform(0.0, 6.0), 1), "jacket": r.random() < 0.5}]
    if r.random() < 0.3 and any("to" in s or "wait" in s for s in person["path"]):
        person["loop"] = True
    if r.random() < 0.2:
        person["speed_scale"] = round(r.uniform(0.1, 3.0), 2)
    if r.random() < 0.25:
        person["react"] = r.choice(["social_force", "orca"])
    return person


def _extremes(r: random.Random, scene: dict, b: Bounds) -> None:
    width = r.choice([160, 320, 640, 1280])
    scene["robot"].update(
        camera_height=round(r.uniform(0.2, 2.0), 2), camera_pitch=round(r.uniform(-0.8, 0.8), 2),
        limits={"max_v": round(r.uniform(0.0, 3.0), 2), "max_w": round(r.uniform(0.0, 10.0), 2),
                "max_acc_v": round(r.uniform(0.01, 10.0), 2), "max_acc_w": round(r.uniform(0.01, 20.0), 2)},
        cmd_timeout=round(r.uniform(0.01, 2.0), 2), control_rate=r.choice([1, 5, 20, 50, 200, 500]))
    scene["camera"] = {"resolution": [width, width * 9 // 16], "fps": r.choice([6, 15, 30]),
                       "latency": round(r.uniform(0.0, 1.0), 2),
                       "effects": {"motion_blur": r.random() < 0.5, "noise_std": round(r.uniform(0.0, 50.0), 1),
                                   "auto_exposure": r.random() < 0.5, "gain": round(r.uniform(0.1, 4.0), 2),
                                   "drop_rate": round(r.uniform(0.0, 0.9), 2)}}
    scene["detector"] = {"false_positive_rate": round(r.uniform(0.0, 10.0), 2), "jitter": round(r.uniform(0.0, 0.5), 2),
                         "merge_prob": round(r.random(), 2), "min_visible_fraction": round(r.random(), 2),
                         "miss_base": round(r.random(), 2), "score_threshold": round(r.random(), 2)}
    scene["physics"] = {"timestep": r.choice([0.0005, 0.001, 0.002, 0.005])}
    scene["arena"]["lighting"] = {"intensity": round(r.uniform(0.0, 3.0), 2), "changes": [
        {"at": round(r.uniform(0.0, 6.0), 1), "scale": round(r.uniform(0.0, 3.0), 2), "ramp": round(r.uniform(0.0, 3.0), 1)}]}
    scene["faults"] = {"blackouts": [{"at": round(r.uniform(0.0, 6.0), 1), "duration": round(r.uniform(0.001, 3.0), 3)}],
                       "extra_latency": round(r.uniform(0.0, 1.0), 2),
                       "odometry_yaw_drift": round(r.uniform(-0.5, 0.5), 2)}
    if r.random() < 0.5:
        scene["faults"]["cut_in"] = {"at": round(r.uniform(0.0, 4.0), 1), "start": _point(r, b),
                                     "approach": round(r.uniform(0.5, 2.0), 2), "hold": round(r.uniform(0.0, 3.0), 1),
                                     "speed": round(r.uniform(0.05, 3.0), 2), "similarity": round(r.random(), 2)}
    scene["duration"] = round(r.uniform(0.1, 8.0), 1)


def random_scene(seed: int, index: int, extreme: bool = False) -> dict:
    """Scenario mapping number ``index`` of ``seed`` (the same mapping for the same pair)."""
    r = random.Random(f"{seed}/{index}/{extreme}")
    arena, bounds = _arena(r)
    scene = {"description": f"scene_audit seed {seed} scene {index}", "duration": 8.0, "arena": arena,
             "robot": {"start": {"x": 0.0, "y": 0.0, "yaw": 0.0}},
             "follow": {"target": "p0", "distance": round(r.uniform(0.3, 5.0), 2),
                        "start_after": r.choice([0.0, 0.0, 1.5])},
             "people": [_person(r, i, bounds) for i in range(r.randint(1, 14))]}
    if extreme:
        _extremes(r, scene, bounds)
    return scene


def run_one(scene: Path, variant: str, out: Path) -> dict:
    """``mpf run`` of one scene and variant in a child process: exit code, the last line of
    stderr, and the metrics' contacts when it ran."""
    how = ["--controller", "oracle"] if variant == "oracle" else ["--pipeline", variant]
    done = subprocess.run([sys.executable, "-m", "mpf", "run", str(scene), *how, "--out", str(out), "--overwrite",
                           "--quiet"], capture_output=True, text=True)
    lines = done.stderr.strip().splitlines()
    row = {"scene": scene.stem, "variant": variant, "exit": done.returncode, "said": lines[-1] if lines else ""}
    if done.returncode == 0:
        metrics = json.loads((out / "metrics.json").read_text())
        row.update(collisions=metrics["collisions"], at_fault=metrics["at_fault_collisions"])
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", type=int, default=24, help="scenes to draw (default 24)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the draws (default 0)")
    parser.add_argument("--extreme", action="store_true", help="also draw robot, camera, detector, physics, faults")
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), help="oracle and/or pipeline variants")
    parser.add_argument("--out", type=Path, default=Path("runs/scene_audit"), help="folder of the scenes and runs")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    rows = []
    for index in range(args.scenes):
        path = args.out / f"scene_{index:03d}.yaml"
        write_text_atomic(path, yaml.safe_dump(random_scene(args.seed, index, args.extreme), sort_keys=False))
        for variant in args.variants:
            row = run_one(path, variant, args.out / f"{path.stem}_{variant}")
            rows.append(row)
            shown = row["said"] if row["exit"] else f"collisions {row['collisions']}, at fault {row['at_fault']}"
            print(f"{path.stem} {variant:<10} exit {row['exit']}  {shown}", flush=True)
    defects = [row for row in rows if row["exit"] not in (0, 2)]
    refused = sum(row["exit"] == 2 for row in rows)
    print(f"{len(rows)} runs: {len(rows) - refused - len(defects)} ran, {refused} refused with one line, "
          f"{len(defects)} crashed")
    write_json_atomic(args.out / "audit.json", rows)
    sys.exit(1 if defects else 0)


if __name__ == "__main__":
    main()
