"""The oracle person detector on synthetic label images (no MuJoCo)."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mpf.configio import ConfigError, field_docs, load
from mpf.tracker.geometry import iou_matrix
from sim.detector import DetectorNoise, FrameTruth, OracleDetector
from sim.detector.model import MIN_BOX_PX, valid_box
from sim.groundtruth import PersonView, visible_boxes

W, H = 640, 360
QUIET = dataclasses.replace(DetectorNoise.perfect(), score_threshold=0.0)
"""No errors at all and no threshold: a base to switch single error sources on."""


def scene(rects, size=(H, W), depth=3.0, keypoints=None) -> FrameTruth:
    """People as filled rectangles [u0, v0, u1, v1] (int px), later ones in front.

    Visible fraction = visible pixels / rectangle area inside and outside the image;
    unoccluded fraction = visible pixels / rectangle area inside the image;
    keypoints default to a neck at 18 % below the top and ankles at the bottom corners.
    """
    labels = np.full(size, -1, dtype=int)
    for k, (u0, v0, u1, v1) in enumerate(rects):
        labels[max(v0, 0):v1, max(u0, 0):u1] = k
    boxes, counts = visible_boxes(labels, len(rects))
    def area(u0, v0, u1, v1):
        return max(u1 - u0, 0) * max(v1 - v0, 0)

    def inside(u0, v0, u1, v1):
        return area(max(u0, 0), max(v0, 0), min(u1, size[1]), min(v1, size[0]))

    views = tuple(PersonView(box, float(c) / area(*r) if box is not None else 0.0, int(c), None,
                             float(c) / inside(*r) if box is not None else 0.0)
                  for box, c, r in zip(boxes, counts, rects))
    if keypoints is None:
        keypoints = np.array([[[0.5 * (u0 + u1), v0 + 0.18 * (v1 - v0), depth],
                               [u0 + 0.25 * (u1 - u0), v1 - 3.0, depth],
                               [u1 - 0.25 * (u1 - u0), v1 - 3.0, depth]]
                              for u0, v0, u1, v1 in rects]).reshape(len(rects), 3, 3)
    return FrameTruth(labels, views, keypoints,
                      tuple(np.array(r, float) for r in rects))


def run(cfg: DetectorNoise, truth: FrameTruth, frames: int, seed: int = 0):
    detector = OracleDetector(cfg, np.random.default_rng(seed))
    return [detector.detect(truth) for _ in range(frames)]


def test_perfect_returns_the_visible_boxes_and_keypoints():
    truth = scene([[300, 60, 360, 300], [100, 80, 150, 280], [330, 150, 420, 340]])
    detections = OracleDetector(DetectorNoise.perfect(), np.random.default_rng(1)).detect(truth)
    expected = sorted((v.box for v in truth.views), key=lambda b: b[0])
    assert [d.box.tolist() for d in detections] == [b.tolist() for b in expected]
    assert all(d.score == 1.0 for d in detections)
    front = next(d for d in detections if d.box[0] == 330)
    np.testing.assert_array_equal(front.keypoints[:, :2], truth.keypoints[2][:, :2])
    assert front.keypoints[:, 2].tolist() == [1.0, 1.0, 1.0]


def test_output_is_sorted_by_left_edge():
    truth = scene([[500, 50, 560, 300], [20, 50, 80, 300], [250, 50, 310, 300]])
    for detections in run(dataclasses.replace(DetectorNoise(), false_positive_rate=1.0), truth, 50):
        lefts = [d.box[0] for d in detections]
        assert lefts == sorted(lefts)


def test_jitter_std_matches_config_per_edge():
    truth = scene([[200, 60, 300, 260]])  # 100 px wide, 200 px tall
    cfg = dataclasses.replace(QUIET, jitter=0.03)
    boxes = np.array([d[0].box for d in run(cfg, truth, 3000)])
    errors = boxes - truth.views[0].box
    np.testing.assert_allclose(errors.std(0), [3.0, 6.0, 3.0, 6.0], rtol=0.07)
    np.testing.assert_allclose(errors.mean(0), 0.0, atol=0.4)
    mean_iou = np.mean(iou_matrix(boxes, truth.views[0].box[None])[:, 0])
    assert 0.88 < mean_iou < 0.94


def test_jittered_boxes_stay_valid_in_the_image():
    truth = scene([[0, 0, 12, 40], [630, 330, 640, 360]])
    cfg = dataclasses.replace(QUIET, jitter=0.5, min_height_px=0.0)
    for detections in run(cfg, truth, 300):
        for d in detections:
            assert 0.0 <= d.box[0] and d.box[2] <= W and 0.0 <= d.box[1] and d.box[3] <= H
            assert d.box[2] > d.box[0] + 1.0 and d.box[3] > d.box[1] + 1.0


def test_valid_box_orders_clips_and_widens():
    np.testing.assert_array_equal(valid_box(np.array([50.0, 30.0, 10.0, 5.0]), W, H), [10, 5, 50, 30])
    np.testing.assert_array_equal(valid_box(np.array([-20.0, 359.5, -5.0, 400.0]), W, H),
                                  [0, H - MIN_BOX_PX, MIN_BOX_PX, H])


def miss_rate(cfg: DetectorNoise, truth: FrameTruth, frames: int = 3000) -> float:
    return float(np.mean([len(d) == 0 for d in run(cfg, truth, frames)]))


def test_miss_rate_rises_with_occlusion_and_small_size():
    cfg = dataclasses.replace(DetectorNoise(), false_positive_rate=0.0, score_threshold=0.0)
    clear = scene([[200, 40, 300, 340]])
    occluded = scene([[200, 40, 300, 340], [150, 40, 270, 360]])   # person 0: 30 % visible
    small = scene([[300, 100, 310, 128]])                            # 28 px tall
    rates = [miss_rate(cfg, t) for t in (clear, occluded)]
    # the occluder (person 1) is detected too; count frames without a box near person 0
    occ_hits = [any(d.box[2] > 285 for d in dets) for dets in run(cfg, occluded, 3000)]
    rates[1] = 1.0 - float(np.mean(occ_hits))
    rates.append(miss_rate(cfg, small))
    fraction = occluded.views[0].visible_fraction
    expected = [0.02, 0.02 + 0.5 * (1 - fraction) ** 2, 0.02 + 0.4 * (48 - 28) / (48 - 20)]
    np.testing.assert_allclose(rates, expected, atol=0.025)
    assert rates[0] < rates[1] and rates[0] < rates[2]


def test_scores_fall_with_occlusion_and_default_threshold_keeps_most():
    cfg = dataclasses.replace(DetectorNoise(), miss_base=0.0, miss_occlusion=0.0, miss_small=0.0,
                              false_positive_rate=0.0, score_threshold=0.0)
    clear = [d[0].score for d in run(cfg, scene([[200, 40, 300, 340]]), 500)]
    half = [d[0].score for d in run(cfg, scene([[200, 40, 300, 340], [250, 0, 400, 360]]), 500)
            if d[0].box[0] < 240]
    assert np.mean(clear) > np.mean(half) + 0.05
    assert np.mean(np.array(clear) > 0.7) > 0.99 and np.mean(np.array(half) > 0.7) > 0.9


def test_tiny_and_hidden_people_are_never_detected():
    truth = scene([[100, 100, 108, 118],        # 18 px tall
                   [274, 50, 334, 300],         # 10 % visible beside person 2
                   [280, 0, 400, 360],
                   [500, 100, 540, 200],        # fully behind person 4
                   [480, 80, 560, 220]])
    assert truth.views[1].visible_fraction < 0.15 and truth.views[3].box is None
    cfg = dataclasses.replace(DetectorNoise(), false_positive_rate=0.0, miss_base=0.0,
                              score_threshold=0.0, jitter=0.0, extend_occluded=0.0)
    for detections in run(cfg, truth, 200):
        assert [d.box.tolist() for d in detections] == [truth.views[2].box.tolist(),
                                                        truth.views[4].box.tolist()]


def test_heavily_overlapping_people_merge_at_merge_prob():
    truth = scene([[200, 40, 300, 340], [220, 60, 310, 350]])
    assert iou_matrix(truth.views[0].box, truth.views[1].box)[0, 0] >= 0.5
    runs = run(dataclasses.replace(QUIET, merge_prob=0.5), truth, 2000)
    merged = [d for d in runs if len(d) == 1]
    assert abs(len(merged) / len(runs) - 0.5) < 0.04
    assert all(len(d) == 2 for d in runs if len(d) != 1)
    union = [200, 40, 310, 350]
    assert merged[0][0].box.tolist() == union
    # keypoints of the larger (more pixels) person: person 1 is in front, fully visible
    np.testing.assert_array_equal(merged[0][0].keypoints[:, :2], truth.keypoints[1][:, :2])


def test_merged_box_takes_the_higher_score():
    truth = scene([[200, 40, 300, 340], [220, 60, 310, 350]])
    cfg = dataclasses.replace(DetectorNoise(), merge_prob=1.0, score_std=0.0, miss_base=0.0,
                              miss_occlusion=0.0, false_positive_rate=0.0, score_threshold=0.0)
    (detection,) = run(cfg, truth, 1)[0]
    assert detection.score == pytest.approx(cfg.score_max)


def test_separated_people_never_merge():
    truth = scene([[200, 40, 300, 340], [250, 100, 350, 360]])   # IoU 0.27
    assert iou_matrix(truth.views[0].box, truth.views[1].box)[0, 0] < 0.5
    runs = run(dataclasses.replace(QUIET, merge_prob=1.0), truth, 200)
    assert all(len(d) == 2 for d in runs)


def test_false_positive_count_averages_the_default_rate():
    frames = 20000
    counts = [len(d) for d in run(dataclasses.replace(QUIET, false_positive_rate=0.02), scene([]), frames)]
    assert abs(np.mean(counts) - 0.02) < 4 * np.sqrt(0.02 / frames)


def test_false_positives_avoid_people_and_are_person_shaped():
    truth = scene([[100, 40, 200, 340], [400, 60, 480, 300]])
    cfg = dataclasses.replace(QUIET, false_positive_rate=0.6, score_threshold=DetectorNoise().score_threshold)
    frames = 2000
    runs = run(cfg, truth, frames, seed=3)
    false = [d for dets in runs for d in dets if d.box.tolist() not in
             (truth.views[0].box.tolist(), truth.views[1].box.tolist())]
    # a few boxes find no free place in PLACEMENT_ATTEMPTS tries; none are lost here
    assert abs(len(false) / frames - 0.6) < 4 * np.sqrt(0.6 / frames)
    person = truth.labels >= 0
    for d in false:
        c0, r0, c1, r1 = np.floor(d.box[:2]).astype(int).tolist() + np.ceil(d.box[2:]).astype(int).tolist()
        assert person[r0:r1, c0:c1].mean() <= 0.1
        h, w = d.box[3] - d.box[1], d.box[2] - d.box[0]
        assert 40 <= h <= 300 and 2.0 - 1e-9 <= h / w <= 3.0 + 1e-9 and 0.7 < d.score <= 0.85
        assert d.keypoints[:, 2].tolist() == [1.0, 1.0, 1.0]
        assert d.box[0] <= d.keypoints[0, 0] <= d.box[2] and d.box[1] <= d.keypoints[0, 1] <= d.box[3]


def test_false_box_sizes_scale_with_image_height():
    truth = scene([], size=(720, 1280))
    false = [d for dets in run(dataclasses.replace(QUIET, false_positive_rate=2.0), truth, 100) for d in dets]
    heights = np.array([d.box[3] - d.box[1] for d in false])
    assert heights.min() >= 80 and heights.max() <= 600 and heights.max() > 400


def test_keypoints_respect_occlusion_border_and_depth():
    # person 0's left ankle is covered by person 1; its right ankle lies below the image
    rects = [[200, 100, 260, 380], [180, 330, 225, 360]]
    kp = np.array([[[230, 150, 3.0], [210, 350, 3.0], [250, 370, 3.0]],
                   [[202, 335, 3.0], [190, 358, 3.0], [215, 358, -1.0]]])
    truth = scene(rects, keypoints=kp)
    cfg = dataclasses.replace(QUIET, min_height_px=0.0, min_visible_fraction=0.0)
    by_left = {d.box[0]: d for d in run(cfg, truth, 1)[0]}
    assert by_left[200].keypoints[:, 2].tolist() == [1.0, 0.0, 0.0]
    assert np.isnan(by_left[200].keypoints[1:, :2]).all()
    assert by_left[180].keypoints[:, 2].tolist() == [1.0, 1.0, 0.0]   # third is behind the camera


@pytest.mark.parametrize("offset, visible", [(0.0, 1.0), (1.5, 1.0), (2.5, 0.0)])
def test_keypoint_visible_within_two_pixels_of_own_label(offset, visible):
    rects = [[200, 100, 260, 300]]
    kp = np.array([[[260 + offset, 150, 3.0], [210, 297, 3.0], [250, 297, 3.0]]])
    detection = run(QUIET, scene(rects, keypoints=kp), 1)[0][0]
    assert detection.keypoints[0, 2] == visible


def test_keypoint_jitter_std():
    truth = scene([[200, 40, 300, 340]])
    kps = np.array([d[0].keypoints[:, :2] for d in run(dataclasses.replace(QUIET, keypoint_jitter=2.0),
                                                       truth, 2000)])
    np.testing.assert_allclose((kps - truth.keypoints[0][:, :2]).std(0), 2.0, rtol=0.08)


def test_extend_occluded_leans_toward_the_full_extent():
    truth = scene([[200, 40, 300, 340], [150, 200, 400, 360]])  # legs of person 0 hidden
    visible = truth.views[0].box
    cfg = dataclasses.replace(QUIET, extend_occluded=0.25)
    box = next(d.box for d in run(cfg, truth, 1)[0] if d.box[0] == 200)
    np.testing.assert_allclose(box, visible + 0.25 * (np.array([200, 40, 300, 340]) - visible))
    no_full = dataclasses.replace(truth, full_boxes=None)
    box = next(d.box for d in run(cfg, no_full, 1)[0] if d.box[0] == 200)
    np.testing.assert_array_equal(box, visible)


def test_same_seed_same_detections_other_seed_different():
    truth = scene([[200, 40, 300, 340], [220, 60, 310, 350], [450, 80, 500, 200]])
    cfg = dataclasses.replace(DetectorNoise(), false_positive_rate=0.5)

    def flat(seed):
        return [(d.box.tolist(), d.score, np.nan_to_num(d.keypoints, nan=-1).tolist())
                for dets in run(cfg, truth, 30, seed) for d in dets]
    assert flat(7) == flat(7)
    assert flat(7) != flat(8)


def test_config_loads_and_names_the_bad_field():
    cfg = load(DetectorNoise, {"jitter": 0.05, "fp_score": [0.7, 0.8]}, "scene.yaml", "detector")
    assert cfg.jitter == 0.05 and cfg.fp_score == (0.7, 0.8)
    with pytest.raises(ConfigError, match=r"detector\.miss_base.*out of range"):
        load(DetectorNoise, {"miss_base": 1.5}, "scene.yaml", "detector")
    with pytest.raises(ConfigError, match=r"detector: fp_aspect"):
        load(DetectorNoise, {"fp_aspect": [3.0, 2.0]}, "scene.yaml", "detector")
    with pytest.raises(ConfigError, match=r"detector\.jiter: unknown field"):
        load(DetectorNoise, {"jiter": 0.1}, "scene.yaml", "detector")
    assert all(doc for _, _, _, doc in field_docs(DetectorNoise))


def test_frame_truth_rejects_mismatched_keypoints():
    truth = scene([[200, 40, 300, 340]])
    with pytest.raises(ValueError, match="keypoints"):
        FrameTruth(truth.labels, truth.views, np.zeros((2, 3, 3)))
