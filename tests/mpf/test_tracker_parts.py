"""Unit tests of the tracker's pure parts: box geometry, overlap filter, Kalman steps,
association, lifecycle rules, frame helpers, config loading."""
import math

import numpy as np
import pytest

from mpf import configio
from mpf.camera import CameraModel, CameraMount, D435I_COLOR_640x360
from mpf.tracker import kalman
from mpf.tracker.association import AssociationConfig, Innovation, admits, assign
from mpf.tracker.geometry import (OverlapConfig, base_to_odom, iou_matrix, odom_to_base,
                                  overlap_keep)
from mpf.tracker.height import HeightTrackerConfig, ground_point, project_parts
from mpf.tracker.lifecycle import LifecycleConfig, is_confirmed, is_dead
from mpf.tracker.track import Track, track_in_base
from mpf.tracker.width import WidthTrackerConfig
from mpf.tracker.width_model import WidthObservationConfig, camera_point, measure_box
from mpf.types import Pose2D

CAM = CameraModel(D435I_COLOR_640x360, CameraMount(z=0.88))


def test_iou_matrix_values():
    a = np.array([[0, 0, 10, 10], [0, 0, 2, 2], [5, 5, 5, 9]], dtype=float)
    b = np.array([[0, 0, 10, 10], [5, 0, 15, 10], [20, 20, 30, 30]], dtype=float)
    iou = iou_matrix(a, b)
    assert iou.shape == (3, 3)
    np.testing.assert_allclose(iou[0], [1.0, 50 / 150, 0.0])
    np.testing.assert_allclose(iou[1], [4 / 100, 0.0, 0.0])
    np.testing.assert_allclose(iou[2], 0.0)  # zero-area box
    assert iou_matrix(np.zeros((0, 4)), b).shape == (0, 3)


def test_overlap_filter_drops_both_boxes_of_an_overlapping_pair():
    boxes = np.array([[0, 0, 10, 10], [2, 0, 12, 10], [30, 0, 40, 10], [45, 0, 55, 10]], float)
    assert iou_matrix(boxes[:1], boxes[1:2])[0, 0] > 0.5
    for rule in ("paper", "code"):
        keep = overlap_keep(boxes, OverlapConfig(rule=rule))
        np.testing.assert_array_equal(keep, [False, False, True, True])
    assert overlap_keep(boxes, OverlapConfig(rule="off")).all()
    assert overlap_keep(boxes[:1], OverlapConfig()).all()


def test_overlap_filter_uses_the_largest_iou_and_the_rules_differ_at_the_threshold():
    # a-b IoU exactly 0.5; b-c IoU 0.1: b's largest IoU is 0.5
    a, b, c = [0, 0, 3, 1], [1, 0, 4, 1], [3.5, 0, 6, 1]
    boxes = np.array([a, b, c], dtype=float)
    iou = iou_matrix(boxes, boxes)
    assert iou[0, 1] == pytest.approx(0.5) and 0 < iou[1, 2] < 0.5
    np.testing.assert_array_equal(overlap_keep(boxes, OverlapConfig(rule="paper")),
                                  [False, False, True])  # eq. 4: keep only if < delta_iou
    np.testing.assert_array_equal(overlap_keep(boxes, OverlapConfig(rule="code")),
                                  [True, True, True])  # code: drop only if > 0.5
    np.testing.assert_array_equal(
        overlap_keep(boxes, OverlapConfig(rule="paper", threshold=0.08)), [False, False, False])


def test_flat_range_model_is_paper_equation_1():
    cfg = WidthObservationConfig(range_model="flat", real_width=0.55)
    box = np.array([400.0, 50.0, 480.0, 300.0])
    x, z = camera_point(box, CAM, cfg)
    k = CAM.intrinsics
    assert z == pytest.approx(k.fx * 0.55 / 80.0)
    assert x == pytest.approx(z * (440.0 - k.cx) / k.fx)
    with pytest.raises(ValueError):
        camera_point(np.array([10.0, 0, 10.0, 5]), CAM, cfg)


def test_measurement_goes_through_mount_and_odometry():
    cfg = WidthObservationConfig(noise="constant")
    cam = CameraModel(D435I_COLOR_640x360, CameraMount(x=0.2, y=0.1, z=0.88))
    k = CAM.intrinsics
    box = np.array([k.cx - 40, 100, k.cx + 40, 250])  # centred: straight ahead of the lens
    pose = Pose2D(1.0, 2.0, math.pi / 2)
    m = measure_box(box, cam, pose, cfg)
    x, z = camera_point(box, cam, cfg)
    assert x == pytest.approx(0.0, abs=1e-12)
    # ahead of the lens by z in base_link = +y in odom for a robot facing +y
    np.testing.assert_allclose(m.position, [1.0 - 0.1, 2.0 + 0.2 + z], atol=1e-9)
    np.testing.assert_allclose(m.cov, np.eye(2) * 0.5)


def test_range_noise_grows_with_distance_and_lies_along_the_line_of_sight():
    cfg = WidthObservationConfig()
    k = CAM.intrinsics
    pose = Pose2D(0.0, 0.0, 0.0)
    near = measure_box(np.array([k.cx - 120, 0, k.cx + 120, 300]), CAM, pose, cfg)
    far = measure_box(np.array([k.cx - 20, 0, k.cx + 20, 300]), CAM, pose, cfg)
    assert far.cov[0, 0] > 10 * near.cov[0, 0]
    # a person off to the left: the major axis points from the robot to the person
    side = measure_box(np.array([20.0, 0, 80.0, 300]), CAM, pose, cfg)
    evals, evecs = np.linalg.eigh(side.cov)
    major = evecs[:, 1]
    bearing = side.position / np.linalg.norm(side.position)
    assert abs(major @ bearing) == pytest.approx(1.0, abs=1e-6)
    assert evals[1] > 10 * evals[0]


def test_a_box_reading_farther_than_the_prediction_gets_the_far_side_noise():
    cfg = WidthObservationConfig(width_rel_std=0.16, far_rel_std=0.33)
    k = CAM.intrinsics
    pose = Pose2D(0.0, 0.0, 0.0)
    m = measure_box(np.array([k.cx - 60, 0, k.cx + 60, 300]), CAM, pose, cfg)
    reading = float(np.hypot(*(m.position - m.origin)))
    nearer, farther = m.origin + np.array([reading - 0.3, 0.0]), m.origin + np.array([reading + 0.3, 0.0])
    np.testing.assert_allclose(m.at(nearer).cov, m.far_cov)
    np.testing.assert_allclose(m.at(farther).cov, m.cov)
    np.testing.assert_allclose(m.at(None).cov, m.cov)  # a new track starts on the near-side noise
    # straight ahead, the range variance is the (x, x) entry: the far side's is larger
    assert m.far_cov[0, 0] > 3 * m.cov[0, 0]
    np.testing.assert_allclose(m.far_cov[1, 1], m.cov[1, 1])  # the bearing noise is the same
    same = measure_box(np.array([k.cx - 60, 0, k.cx + 60, 300]), CAM, pose, WidthObservationConfig())
    np.testing.assert_allclose(same.at(nearer).cov, same.cov)  # defaults: symmetric, as before


def test_process_noise_scales_with_dt_unless_per_step():
    cfg = kalman.MotionConfig(accel_density=0.5)
    mean, cov = np.array([0.0, 0.0, 1.0, -0.5]), np.eye(4) * 0.01
    short_mean, short = kalman.predict(mean, cov, 1 / 30, cfg)
    long_mean, long = kalman.predict(mean, cov, 1.0, cfg)
    np.testing.assert_allclose(long_mean, [1.0, -0.5, 1.0, -0.5])
    np.testing.assert_allclose(short_mean[:2], [1 / 30, -0.5 / 30])
    assert np.trace(long) > 5 * np.trace(short)
    # two half steps equal one full step (continuous-time noise)
    m2, c2 = kalman.predict(*kalman.predict(mean, cov, 0.5, cfg), 0.5, cfg)
    np.testing.assert_allclose(c2, long, atol=1e-12)
    per_step = kalman.MotionConfig(process_noise="per_step")
    np.testing.assert_allclose(kalman.cv_process_noise(1 / 30, per_step),
                               kalman.cv_process_noise(1.0, per_step))
    np.testing.assert_allclose(np.diag(kalman.cv_process_noise(5.0, per_step)),
                               [0.03, 0.03, 0.05, 0.05])


def test_kalman_update_pulls_towards_the_measurement():
    mean, cov = np.zeros(4), np.eye(4)
    z, r = np.array([1.0, -2.0]), np.eye(2)
    new_mean, new_cov = kalman.update(mean, cov, z, r)
    np.testing.assert_allclose(new_mean[:2], [0.5, -1.0])
    np.testing.assert_allclose(new_cov[:2, :2], np.eye(2) * 0.5)
    residual, s = kalman.innovation(mean, cov, z, r)
    np.testing.assert_allclose(residual, z)
    np.testing.assert_allclose(s, 2 * np.eye(2))


def test_gnn_finds_the_optimal_assignment_where_greedy_does_not():
    # track 0 expects 0.0, track 1 expects 1.0; measurements at 0.6 and 1.7 (1-D squared)
    cost = np.array([[0.36, 2.89], [0.16, 0.49]])
    allowed = np.ones_like(cost, dtype=bool)
    assert sorted(assign(cost, allowed, "gnn")) == [(0, 0), (1, 1)]
    assert sorted(assign(cost, allowed, "greedy")) == [(0, 1), (1, 0)]


def test_assignment_respects_the_gate():
    cost = np.array([[0.1, 0.5], [0.9, 5.0], [7.0, 8.0]])
    allowed = np.array([[True, True], [True, False], [False, False]])
    # the most gated pairs first: track 1 can only take measurement 0
    assert sorted(assign(cost, allowed, "gnn")) == [(0, 1), (1, 0)]
    assert assign(cost, allowed, "greedy") == [(0, 0)]
    assert assign(cost, np.zeros_like(allowed), "gnn") == []
    assert assign(np.zeros((0, 3)), np.zeros((0, 3), bool), "gnn") == []


def test_gates():
    inn = Innovation(np.array([0.3, 0.4]), np.eye(2) * 0.01)  # 0.5 m, 25 in Mahalanobis^2
    assert inn.cost() == pytest.approx(0.25)
    assert inn.mahalanobis2() == pytest.approx(25.0)
    assert not admits(inn, AssociationConfig(gate="chi2", gate_probability=0.999))  # 13.8
    assert admits(Innovation(inn.residual, np.eye(2)), AssociationConfig(gate="chi2"))
    assert admits(inn, AssociationConfig(gate="distance", gate_distance=0.6))
    assert not admits(inn, AssociationConfig(gate="distance", gate_distance=0.4))
    four = Innovation(np.array([3.0, 4.0, 3.0, 4.0]), np.eye(4))  # two points, 5 px each
    assert four.cost() == pytest.approx(25.0)
    nan = Innovation(np.full(2, np.nan), np.eye(2))
    assert not admits(nan, AssociationConfig(gate="distance", gate_distance=1e9))


def test_lifecycle_rules():
    cfg = LifecycleConfig()
    assert not is_confirmed(2, cfg) and is_confirmed(3, cfg)
    assert not is_dead(7.0, 2.0, cfg)
    assert is_dead(7.01, 0.0, cfg) and is_dead(1.0, 2.01, cfg)
    off = LifecycleConfig(max_trace=None, max_coast_time=None)
    assert not is_dead(1e9, 1e9, off)


def test_planar_transforms_and_track_in_base():
    pose = Pose2D(1.0, 2.0, math.pi / 2)
    p = np.array([[1.0, 3.0]])  # 1 m ahead of a robot facing +y
    np.testing.assert_allclose(odom_to_base(p, pose), [[1.0, 0.0]], atol=1e-12)
    np.testing.assert_allclose(base_to_odom(odom_to_base(p, pose), pose), p)
    track = Track(id=1, position=np.array([1.0, 3.0]), velocity=np.array([-1.0, 0.0]),
                  cov=np.diag([0.1, 0.4]), box=np.zeros(4), hits=3, confirmed=True, born=0.0,
                  last_update=1.0, age=1.0, time_since_update=0.0, detection_index=0)
    rel = track_in_base(track, pose)
    assert rel.frame == "base_link" and rel.id == 1
    np.testing.assert_allclose(rel.position, [1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(rel.velocity, [0.0, 1.0], atol=1e-12)  # moving to the robot's left
    np.testing.assert_allclose(rel.cov, np.diag([0.4, 0.1]), atol=1e-12)
    with pytest.raises(ValueError):
        track_in_base(rel, pose)


def test_configs_load_from_yaml_mappings():
    cfg = configio.load(WidthTrackerConfig, {
        "observation": {"real_width": 0.45, "noise": "constant"},
        "motion": {"process_noise": "per_step"},
        "association": {"method": "greedy", "gate": "distance", "gate_distance": 100.0},
        "lifecycle": {"max_coast_time": None}}, "test.yaml")
    assert cfg.observation.real_width == 0.45 and cfg.association.method == "greedy"
    assert cfg.lifecycle.max_coast_time is None and cfg.lifecycle.max_trace == 7.0
    with pytest.raises(configio.ConfigError, match="overlap.threshold"):
        configio.load(WidthTrackerConfig, {"overlap": {"threshold": 1.5}}, "test.yaml")
    height = configio.load(HeightTrackerConfig, {"border_margin": 20}, "test.yaml")
    assert height.border_margin == 20.0 and height.motion.process_noise == "per_step"
    assert height.pixel_var == 100.0 and height.initial_height == 1.6
    docs = configio.field_docs(HeightTrackerConfig)
    assert all(doc for _, _, _, doc in docs)


def test_keypoint_projection_and_floor_back_projection_agree():
    pose = Pose2D(0.5, -1.0, 0.4)
    states = np.array([[3.0, 0.0, 1.5, 0.2, 0.0], [4.0, 1.0, 1.4, 0.0, 0.0]])
    batch = project_parts(states, ("neck", "ankle"), CAM, pose)
    assert batch.shape == (2, 4)
    for state, row in zip(states, batch):
        np.testing.assert_allclose(project_parts(state, ("neck", "ankle"), CAM, pose), row)
        np.testing.assert_allclose(ground_point(row[2:], CAM, pose), state[:2], atol=1e-9)
    assert row[1] < row[3]  # the neck is above the ankle in the image
    k = CAM.intrinsics
    assert ground_point(np.array([k.cx, k.cy - 10.0]), CAM, pose) is None  # above the horizon


def test_gate_floor_admits_near_pairs_the_chi2_gate_rejects():
    from mpf.tracker.association import AssociationConfig, Innovation, admits
    tight = Innovation(np.array([0.3, 0.0]), np.eye(2) * 1e-4)  # 30 sigma away, 0.3 m
    assert not admits(tight, AssociationConfig())
    assert admits(tight, AssociationConfig(gate_floor=0.5))
    far = Innovation(np.array([0.8, 0.0]), np.eye(2) * 1e-4)
    assert not admits(far, AssociationConfig(gate_floor=0.5))
