"""The ground truth of a capture, rendered only where people can be (``render_regions``,
``Renderer.segment``, ``frame_views``), against the whole-image method it replaced: a
full-resolution segmentation render (MuJoCo's own segmentation renderer), its label
image, boxes and pixel counts, and the silhouette of every person.

Real frames of built-in scenes with the robot turning and driving at random (people
occluding each other, leaving the image at its sides, coming close): every box within
1 px of the full-resolution one, every visible fraction within 0.02, the same people in
view, and labels that differ on at most a few edge pixels.
"""
from __future__ import annotations

from functools import lru_cache

import mujoco
import numpy as np
import pytest

from mpf.types import Command
from sim.camera import CAMERA_NAME, Renderer
from sim.groundtruth import (frame_views, label_image, outline, render_regions,
                             silhouette_area, visible_boxes)
from sim.scenario import load_scenario, resolve_scenario
from sim.world import World

SCENES = ("default", "crowd", "corridor1", "close_range", "multi_crossings")
FRAMES = 40
"""Frames compared per scene, one every 0.3 s of random driving."""


def whole_image_truth(renderer: mujoco.Renderer, world: World, shapes) -> tuple[np.ndarray, list]:
    """The replaced method: (H, W) labels and (box, visible fraction) per person."""
    renderer.update_scene(world.data, world.model.camera(CAMERA_NAME).id, mujoco.MjvOption())
    seg = renderer.render()
    ids = np.where(seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM), seg[..., 0], -1)
    labels = label_image(ids, world.geom_to_person)
    boxes, counts = visible_boxes(labels, len(world.people))
    k = world.camera.intrinsics
    truth = []
    for box, count, shape in zip(boxes, counts, shapes):
        full = silhouette_area(shape, k)[0]
        truth.append((box, min(1.0, count / full) if full > 0 else 1.0))
    return labels, truth


@lru_cache(maxsize=None)
def compare_scene(name: str) -> dict:
    """Worst errors of one scene and counts of the cases its frames covered."""
    scenario, source = load_scenario(name)
    world = World(resolve_scenario(scenario, 0), source, 0)
    k = world.camera.intrinsics
    fast = Renderer(world.model, scenario.camera, scenario.arena.lighting.shadows)
    reference = mujoco.Renderer(world.model, k.height, k.width)
    reference.enable_segmentation_rendering()
    for flag in (mujoco.mjtRndFlag.mjRND_REFLECTION, mujoco.mjtRndFlag.mjRND_SKYBOX):
        reference.scene.flags[flag] = False
    reference.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = scenario.arena.lighting.shadows
    rng = np.random.default_rng(7)
    out = dict(box_px=0.0, fraction=0.0, label_px=0, views=0, occluded=0, cut=0, partial_render=0)
    try:
        for frame in range(FRAMES):
            world.robot.command(Command(rng.uniform(-0.3, 1.0), rng.uniform(-1.5, 1.5)), world.time)
            for _ in range(15):  # 0.3 s at 50 Hz
                world.update_people()
                world.robot.control_step(world.time)
                world.step(10)
            world.update_people()
            mujoco.mj_kinematics(world.model, world.data)
            mujoco.mj_camlight(world.model, world.data)
            pose = world.camera_pose()
            shapes = [outline(p.convex_parts_world(), pose, k) for p in world.people]
            regions, owner = render_regions(shapes, k)
            labels, views = frame_views(fast.segment(world.data, regions), regions, owner, shapes,
                                        world.geom_to_person, k)
            ref_labels, ref = whole_image_truth(reference, world, shapes)
            out["label_px"] = max(out["label_px"], int(np.count_nonzero(labels != ref_labels)))
            out["partial_render"] += sum((u1 - u0) * (v1 - v0) for u0, v0, u1, v1 in regions) < k.width * k.height
            for i, (view, (box, fraction)) in enumerate(zip(views, ref)):
                assert (view.box is None) == (box is None), (name, frame, i, view.box, box)
                if box is None:
                    continue
                out["views"] += 1
                out["box_px"] = max(out["box_px"], float(np.abs(view.box - box).max()))
                out["fraction"] = max(out["fraction"], abs(view.visible_fraction - fraction))
                out["occluded"] += view.unoccluded_fraction < 0.9
                out["cut"] += bool(box[0] == 0 or box[2] == k.width or box[1] == 0 or box[3] == k.height)
    finally:
        fast.close()
        reference.close()
    return out


@pytest.mark.parametrize("name", SCENES)
def test_region_ground_truth_matches_the_whole_image_render(name):
    worst = compare_scene(name)
    print(name, worst)
    assert worst["box_px"] <= 1.0, worst
    assert worst["fraction"] <= 0.02, worst
    assert worst["label_px"] <= 20, worst
    assert worst["views"] >= FRAMES // 2 and worst["partial_render"] > 0, worst


def test_the_frames_cover_occlusion_and_image_border_cuts():
    """Across the scenes the comparison saw people occluded and people cut by the image
    border (so both cases are in the errors above)."""
    seen = [compare_scene(name) for name in ("crowd", "corridor1")]
    assert sum(s["occluded"] for s in seen) >= 20, seen
    assert sum(s["cut"] for s in seen) >= 20, seen
