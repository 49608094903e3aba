"""Width- and height-based trackers on synthetic scenes.

People are vertical cylinders of width 0.55 m (box = projected silhouette, clipped to the
image) with a neck point and two ankle points; the camera is a D435i colour camera at
640x360, 0.88 m above base_link; the robot moves in odom.
"""
import dataclasses
import math

import numpy as np
import pytest

from mpf.camera import CameraModel, CameraMount, D435I_COLOR_640x360
from mpf.tracker import HeightTracker, WidthTracker, WidthTrackerConfig, track_in_base
from mpf.tracker.association import AssociationConfig
from mpf.tracker.lifecycle import LifecycleConfig
from mpf.tracker.width_model import (EdgeMeasurement, GroundMeasurement, WidthObservationConfig, measure_box,
                                     measure_detection_box)
from mpf.types import Detection, Odometry, Pose2D

CAM = CameraModel(D435I_COLOR_640x360, CameraMount(z=0.88))
RADIUS = 0.275
RIM = np.linspace(0.0, 2 * math.pi, 720, endpoint=False)


def odom(x=0.0, y=0.0, yaw=0.0, stamp=0.0):
    return Odometry(stamp, Pose2D(x, y, yaw), 0.0, 0.0)


def to_base(points, pose):
    """(N, 3) odom points -> base_link (independent of the code under test)."""
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    d = np.atleast_2d(points) - np.array([pose.x, pose.y, 0.0])
    return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], d[:, 2]], axis=1)


def person(xy, pose, height=1.75, neck=1.45, keypoints=True):
    """Detection of a cylinder person standing at odom ``xy`` seen from ``pose``."""
    x, y = xy
    rims = [np.stack([x + RADIUS * np.cos(RIM), y + RADIUS * np.sin(RIM),
                      np.full(RIM.size, z)], axis=1) for z in (0.0, height)]
    uv, depth = CAM.project(to_base(np.concatenate(rims), pose))
    assert np.all(depth > 0)
    k = CAM.intrinsics
    box = np.array([max(uv[:, 0].min(), 0.0), max(uv[:, 1].min(), 0.0),
                    min(uv[:, 0].max(), k.width), min(uv[:, 1].max(), k.height)])
    if not keypoints:
        return Detection(box, 0.9)
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    side = 0.1 * np.array([-s, c])  # ankles 0.1 m to either side, as seen by the robot
    parts = np.array([[x, y, neck], [*(np.array(xy) + side), 0.0], [*(np.array(xy) - side), 0.0]])
    uv, _ = CAM.project(to_base(parts, pose))
    inside = (uv[:, 0] >= 0) & (uv[:, 0] < k.width) & (uv[:, 1] >= 0) & (uv[:, 1] < k.height)
    return Detection(box, 0.9, np.column_stack([uv, inside.astype(float)]))


def noisy(det, rng, px):
    return dataclasses.replace(det, box=det.box + rng.normal(0.0, px, 4))


def hide_ankles(det):
    kp = det.keypoints.copy()
    kp[1:, 2] = 0.0
    return dataclasses.replace(det, keypoints=kp)


def nearest(tracks, xy):
    return min(tracks, key=lambda t: np.linalg.norm(t.position - xy))


# --------------------------------------------------------------------------- width

@pytest.mark.parametrize("distance", [0.5, 0.75, 1.0, 2.0, 3.5, 5.0, 7.0])
@pytest.mark.parametrize("side", [0.0, 0.5, -0.95])
def test_distance_from_box_width_is_exact(distance, side):
    """``side`` is the bearing as a fraction of the widest one keeping the box in the image."""
    k = CAM.intrinsics
    widest = min(math.atan(k.cx / k.fx), math.atan((k.width - k.cx) / k.fx))
    bearing = side * (widest - math.asin(RADIUS / distance))
    xy = distance * np.array([math.cos(bearing), math.sin(bearing)])
    pose = Pose2D(0.0, 0.0, 0.0)
    det = person(xy, pose)
    assert 0 < det.box[0] and det.box[2] < CAM.intrinsics.width
    m = measure_box(det.box, CAM, pose, WidthObservationConfig())
    # the camera is above base_link's origin, so base distance = camera distance
    assert np.linalg.norm(m.position) == pytest.approx(distance, rel=0.01)
    assert math.atan2(m.position[1], m.position[0]) == pytest.approx(bearing, abs=1e-3)


def test_flat_model_underestimates_near_people():
    """Paper eq. 1 reads the tangent-point depth: ~16 % short at 0.5 m, ~1 % at 2 m."""
    pose = Pose2D(0.0, 0.0, 0.0)
    flat = WidthObservationConfig(range_model="flat")
    near = measure_box(person((0.5, 0.0), pose).box, CAM, pose, flat).position[0]
    far = measure_box(person((2.0, 0.0), pose).box, CAM, pose, flat).position[0]
    assert near == pytest.approx(math.sqrt(0.5 ** 2 - RADIUS ** 2), rel=0.01)
    assert 0.97 < far / 2.0 < 1.0


def test_walking_person_velocity_converges():
    rng = np.random.default_rng(3)
    tracker = WidthTracker()
    start, vel = np.array([5.0, -1.0]), np.array([-0.3, 0.4])
    t, estimates, ids = 0.0, [], set()
    while t < 6.0:
        pos = start + vel * t
        tracks = tracker.update([noisy(person(pos, Pose2D(0, 0, 0)), rng, 1.0)], CAM,
                                odom(stamp=t), t)
        assert len(tracks) == 1
        ids.add(tracks[0].id)
        if t > 5.0:
            estimates.append((tracks[0].position - pos, tracks[0].velocity))
        t += rng.uniform(0.025, 0.045)
    assert ids == {1}
    errors, velocities = map(np.array, zip(*estimates))
    assert np.abs(errors).mean(axis=0).max() < 0.15
    np.testing.assert_allclose(velocities.mean(axis=0), vel, atol=0.1)
    assert tracks[0].confirmed and tracks[0].hits > 100


def test_constant_velocity_person_is_tracked_within_10_cm_after_2_s_of_noisy_boxes():
    rng = np.random.default_rng(7)
    tracker = WidthTracker()
    start, vel = np.array([3.0, 0.6]), np.array([0.5, -0.2])
    errors = []
    for i in range(45):  # 3 s at 15 Hz, box edges jittered by 2 px
        t = i / 15
        pos = start + vel * t
        tracks = tracker.update([noisy(person(pos, Pose2D(0, 0, 0)), rng, 2.0)], CAM, odom(stamp=t), t)
        if t >= 2.0:
            errors.append(np.linalg.norm(tracks[0].position - pos))
    assert np.mean(errors) < 0.1, np.mean(errors)


def test_track_stays_fixed_in_odom_while_robot_turns_and_drives():
    tracker = WidthTracker()
    target = np.array([4.0, 1.0])
    for i in range(90):  # 3 s: turn from -0.2 rad to +0.5 rad while driving forward
        t = i / 30
        pose = Pose2D(0.3 * t, 0.1 * t, -0.2 + 0.7 * t / 3)
        tracks = tracker.update([person(target, pose)], CAM, odom(pose.x, pose.y, pose.yaw, t), t)
        assert [tr.id for tr in tracks] == [1]
        np.testing.assert_allclose(tracks[0].position, target, atol=0.02)
        rel = track_in_base(tracks[0], pose)
        np.testing.assert_allclose(rel.position, to_base([*target, 0.0], pose)[0, :2], atol=0.02)
    assert np.linalg.norm(tracks[0].velocity) < 0.05


def crossing_run(method):
    """Two standing people start walking +y during a 0.5 s frame gap; returns
    {person: id of the track nearest to them} after they walked on."""
    cfg = WidthTrackerConfig(association=AssociationConfig(
        method=method, gate="distance", gate_distance=1.0))
    tracker = WidthTracker(cfg)
    a, b = np.array([3.0, 0.0]), np.array([3.3, 0.6])
    pose = Pose2D(0.0, 0.0, 0.0)
    for i in range(20):
        tracks = tracker.update([person(a, pose), person(b, pose)], CAM, odom(stamp=i / 30), i / 30)
    ids = {"a": nearest(tracks, a).id, "b": nearest(tracks, b).id}
    assert ids == {"a": 1, "b": 2}
    walk = np.array([0.0, 0.9])
    t0 = 19 / 30 + 0.5
    for i in range(5):
        t = t0 + i / 30
        pa, pb = a + walk * (t - 19 / 30), b + walk * (t - 19 / 30)
        tracks = tracker.update([person(pa, pose), person(pb, pose)], CAM, odom(stamp=t), t)
    return {"a": nearest(tracks, pa).id, "b": nearest(tracks, pb).id}


def test_gnn_keeps_ids_where_greedy_swaps():
    # after the gap, a's detection is nearer to b's track than b's own: greedy gives it
    # to b, leaving a's track unmatched and b's detection to a new track
    assert crossing_run("gnn") == {"a": 1, "b": 2}
    greedy = crossing_run("greedy")
    assert greedy["a"] == 2 and greedy["b"] == 3


def test_gate_rejects_a_far_detection():
    tracker = WidthTracker()
    pose = Pose2D(0.0, 0.0, 0.0)
    for i in range(10):
        tracker.update([person((3.0, 0.0), pose)], CAM, odom(stamp=i / 30), i / 30)
    tracks = tracker.update([person((3.0, 1.5), pose)], CAM, odom(stamp=10 / 30), 10 / 30)
    assert [t.id for t in tracks] == [1, 2]
    old, new = tracks
    assert old.detection_index is None and new.detection_index == 0
    np.testing.assert_allclose(old.position, [3.0, 0.0], atol=0.05)
    np.testing.assert_allclose(new.position, [3.0, 1.5], atol=0.05)
    # without a gate the same detection would have been taken by the old track
    loose = WidthTracker(WidthTrackerConfig(association=AssociationConfig(
        gate="distance", gate_distance=100.0)))
    for i in range(10):
        loose.update([person((3.0, 0.0), pose)], CAM, odom(stamp=i / 30), i / 30)
    tracks = loose.update([person((3.0, 1.5), pose)], CAM, odom(stamp=10 / 30), 10 / 30)
    assert [t.id for t in tracks] == [1] and tracks[0].detection_index == 0


def widened(det, factor):
    """The detection with its box ``factor`` times as wide about the same centre (a person
    turning to show her shoulders)."""
    u0, v0, u1, v1 = det.box
    half = 0.5 * factor * (u1 - u0)
    return dataclasses.replace(det, box=np.array([0.5 * (u0 + u1) - half, v0, 0.5 * (u0 + u1) + half, v1]))


@pytest.mark.parametrize("continuation_iou", [0.5, None])
def test_box_continuation_keeps_a_widened_box_on_its_track(continuation_iou):
    """A box 1.6x as wide reads her 1.1 m nearer, outside the gate; with box continuation
    (IoU 1 / 1.6 with her last box) her track takes it, without it a second track starts."""
    cfg = WidthTrackerConfig(association=AssociationConfig(gate_floor=0.5, continuation_iou=continuation_iou))
    tracker = WidthTracker(cfg)
    pose = Pose2D(0.0, 0.0, 0.0)
    for i in range(10):
        tracker.update([person((3.0, 0.0), pose)], CAM, odom(stamp=i / 30), i / 30)
    tracks = tracker.update([widened(person((3.0, 0.0), pose), 1.6)], CAM, odom(stamp=10 / 30), 10 / 30)
    if continuation_iou is None:
        assert [(t.id, t.detection_index) for t in tracks] == [(1, None), (2, 0)]
        np.testing.assert_allclose(tracks[1].position, [3.0 / 1.6, 0.0], atol=0.1)
    else:
        assert [(t.id, t.detection_index) for t in tracks] == [(1, 0)]


def test_box_continuation_needs_a_track_matched_in_the_previous_frame():
    """A track that already coasted a frame keeps a stale box: it does not take the widened box."""
    tracker = WidthTracker(WidthTrackerConfig(association=AssociationConfig(gate_floor=0.5, continuation_iou=0.5)))
    pose = Pose2D(0.0, 0.0, 0.0)
    for i in range(10):
        tracker.update([person((3.0, 0.0), pose)], CAM, odom(stamp=i / 30), i / 30)
    tracker.update([], CAM, odom(stamp=10 / 30), 10 / 30)
    tracks = tracker.update([widened(person((3.0, 0.0), pose), 1.6)], CAM, odom(stamp=11 / 30), 11 / 30)
    assert [(t.id, t.detection_index) for t in tracks] == [(1, None), (2, 0)]


def test_confirmation_after_more_than_two_corrections():
    tracker = WidthTracker()
    pose = Pose2D(0.0, 0.0, 0.0)
    seen = []
    for i in range(5):
        tracks = tracker.update([person((3.0, 0.5), pose)], CAM, odom(stamp=i / 30), i / 30)
        seen.append((tracks[0].hits, tracks[0].confirmed))
    assert seen == [(1, False), (2, False), (3, False), (4, True), (5, True)]
    # confirmation is sticky while the track coasts
    tracks = tracker.update([], CAM, odom(stamp=0.2), 0.2)
    assert tracks[0].confirmed and tracks[0].detection_index is None
    eager = WidthTracker(WidthTrackerConfig(lifecycle=LifecycleConfig(confirm_after=0)))
    for i in range(2):
        tracks = eager.update([person((3.0, 0.5), pose)], CAM, odom(stamp=i / 30), i / 30)
    assert tracks[0].confirmed


def test_deletion_by_coast_time():
    cfg = WidthTrackerConfig(lifecycle=LifecycleConfig(max_trace=None, max_coast_time=0.5))
    tracker = WidthTracker(cfg)
    pose = Pose2D(0.0, 0.0, 0.0)
    tracker.update([person((3.0, 0.0), pose)], CAM, odom(stamp=0.0), 0.0)
    tracks = tracker.update([], CAM, odom(stamp=0.45), 0.45)
    assert len(tracks) == 1 and tracks[0].time_since_update == pytest.approx(0.45)
    assert tracker.update([], CAM, odom(stamp=0.55), 0.55) == []


def test_deletion_by_covariance_trace():
    pose = Pose2D(0.0, 0.0, 0.0)
    # reference settings: per-step Q, trace(P) > 7 deletes a coasting track
    cfg = WidthTrackerConfig(
        motion=dataclasses.replace(WidthTrackerConfig().motion, process_noise="per_step"),
        lifecycle=LifecycleConfig(max_trace=7.0, max_coast_time=None))
    tracker = WidthTracker(cfg)
    for i in range(10):
        tracker.update([person((3.0, 0.0), pose)], CAM, odom(stamp=i / 30), i / 30)
    traces, i = [], 10
    while tracks := tracker.update([], CAM, odom(stamp=i / 30), i / 30):
        traces.append(np.trace(tracks[0].cov))
        i += 1
    assert 5 < len(traces) < 60 and np.all(np.diff(traces) > 0)
    # a new track whose covariance already breaks the rule is never started
    strict = WidthTracker(WidthTrackerConfig(lifecycle=LifecycleConfig(max_trace=1.0)))
    assert strict.update([person((3.0, 0.0), pose)], CAM, odom(), 0.0) == []


def test_ids_increase_per_instance_and_reset():
    pose = Pose2D(0.0, 0.0, 0.0)
    cfg = WidthTrackerConfig(lifecycle=LifecycleConfig(max_coast_time=0.05))
    first, second = WidthTracker(cfg), WidthTracker(cfg)
    ids = []
    for i, y in enumerate([0.0, 1.5, 0.0, 1.5]):  # jumps: each detection starts a track
        tracks = first.update([person((3.0, y), pose)], CAM, odom(stamp=i * 0.1), i * 0.1)
        ids.append([t.id for t in tracks])
    assert ids == [[1], [2], [3], [4]]
    assert [t.id for t in second.update([person((3.0, 0.0), pose)], CAM, odom(), 0.0)] == [1]
    first.reset()
    assert [t.id for t in first.update([person((3.0, 0.0), pose)], CAM, odom(), 0.0)] == [1]
    with pytest.raises(ValueError):
        first.update([], CAM, odom(), 0.0)


def test_dropped_frames():
    tracker = WidthTracker()
    pose = Pose2D(0.0, 0.0, 0.0)
    start, vel = np.array([3.0, -0.8]), np.array([0.0, 0.8])
    stamps = [i / 30 for i in range(45)] + [1.5 + 1.0 + i / 30 for i in range(10)]  # 1 s gap
    for t in stamps:
        tracks = tracker.update([person(start + vel * t, pose)], CAM, odom(stamp=t), t)
        assert [tr.id for tr in tracks] == [1]
        assert tracks[0].detection_index == 0
    np.testing.assert_allclose(tracks[0].position, start + vel * stamps[-1], atol=0.05)
    np.testing.assert_allclose(tracks[0].velocity, vel, atol=0.1)


def test_overlapped_boxes_give_no_measurement():
    tracker = WidthTracker()
    pose = Pose2D(0.0, 0.0, 0.0)
    pair = [person((3.0, 0.0), pose), person((3.2, 0.05), pose), person((3.0, 1.2), pose)]
    tracks = tracker.update(pair, CAM, odom(), 0.0)
    assert [t.detection_index for t in tracks] == [2]
    off = WidthTracker(dataclasses.replace(WidthTrackerConfig(), overlap=dataclasses.replace(
        WidthTrackerConfig().overlap, rule="off")))
    assert len(off.update(pair, CAM, odom(), 0.0)) == 3


# -------------------------------------------------------------------------- height

def test_height_tracker_estimates_neck_height():
    tracker = HeightTracker()
    start, vel = np.array([5.0, 0.5]), np.array([-0.2, -0.1])
    for i in range(90):  # the robot drives and turns in odom meanwhile
        t = i / 30
        pos = start + vel * t
        pose = Pose2D(0.2 * t, 0.0, 0.1 * t)
        tracks = tracker.update([person(pos, pose, neck=1.42)], CAM,
                                odom(pose.x, pose.y, pose.yaw, t), t)
        assert [tr.id for tr in tracks] == [1]
    assert tracks[0].height == pytest.approx(1.42, abs=0.03)
    np.testing.assert_allclose(tracks[0].position, pos, atol=0.05)
    np.testing.assert_allclose(tracks[0].velocity, vel, atol=0.15)


def test_height_tracker_follows_with_neck_only_updates():
    tracker = HeightTracker()
    pose = Pose2D(0.0, 0.0, 0.0)
    start, vel = np.array([4.0, -0.5]), np.array([0.0, 0.3])
    for i in range(60):
        t = i / 30
        det = person(start + vel * t, pose, neck=1.5)
        tracks = tracker.update([det if i < 30 else hide_ankles(det)], CAM, odom(stamp=t), t)
        assert [tr.id for tr in tracks] == [1] and tracks[0].detection_index == 0
    np.testing.assert_allclose(tracks[0].position, start + vel * t, atol=0.1)
    assert tracks[0].height == pytest.approx(1.5, abs=0.05)


def test_height_tracker_needs_ankles_and_border_margin_to_start_a_track():
    pose = Pose2D(0.0, 0.0, 0.0)
    close = person((1.6, 0.0), pose)  # the floor is out of view closer than ~2.3 m
    assert close.box[3] == CAM.intrinsics.height and not close.keypoints[1:, 2].any()
    assert close.keypoints[0, 2] == 1.0
    height = HeightTracker()
    for i in range(5):
        assert height.update([close], CAM, odom(stamp=i / 30), i / 30) == []
    width = WidthTracker()
    for i in range(5):
        tracks = width.update([close], CAM, odom(stamp=i / 30), i / 30)
    assert len(tracks) == 1 and tracks[0].confirmed
    np.testing.assert_allclose(tracks[0].position, [1.6, 0.0], atol=0.02)
    # ankles visible but the box touches the left border
    edge = person((4.0, 2.4), pose)
    assert edge.box[0] < 10 and edge.keypoints[1:, 2].all()
    assert HeightTracker().update([edge], CAM, odom(), 0.0) == []
    assert len(HeightTracker().update([person((4.0, 1.2), pose)], CAM, odom(), 0.0)) == 1
    # no keypoints at all: nothing to measure
    assert HeightTracker().update([person((4.0, 0.0), pose, keypoints=False)], CAM, odom(), 0.0) == []


def test_height_track_survives_walking_into_close_range():
    """Once started, a height track continues on the neck when the feet leave the image."""
    tracker = HeightTracker()
    pose = Pose2D(0.0, 0.0, 0.0)
    for i in range(90):
        t = i / 30
        pos = np.array([4.0 - 0.8 * t, 0.0])
        tracks = tracker.update([person(pos, pose)], CAM, odom(stamp=t), t)
        assert [tr.id for tr in tracks] == [1]
    assert pos[0] < 2.0 and not person(pos, pose).keypoints[1:, 2].any()
    np.testing.assert_allclose(tracks[0].position, pos, atol=0.1)


def test_side_cut_drop_ignores_boxes_cut_by_the_image_side():
    pose = Pose2D(0.0, 0.0, 0.0)
    cut = person((2.0, 1.45), pose)  # partly left of the image: the box is too narrow
    assert cut.box[0] == 0.0
    paper = WidthTrackerConfig(observation=WidthObservationConfig(side_cut="width"))
    plain = WidthTracker(paper).update([cut], CAM, odom(), 0.0)
    assert np.linalg.norm(plain[0].position) > 1.1 * math.hypot(2.0, 1.45)
    cfg = WidthTrackerConfig(observation=WidthObservationConfig(side_cut="drop"))
    assert WidthTracker(cfg).update([cut], CAM, odom(), 0.0) == []
    whole = WidthTracker(cfg).update([person((2.0, 0.5), pose)], CAM, odom(), 0.0)
    np.testing.assert_allclose(whole[0].position, [2.0, 0.5], atol=0.02)


def _approach_then_stand(cfg, y=0.45, stop=0.75, speed=1.0):
    """Track one person walking at ``speed`` from 3 m toward a standing robot along
    y = ``y``, standing still at x = ``stop`` for 1 s; returns (truth, estimate, box) per frame."""
    tracker, pose, out = WidthTracker(cfg), Pose2D(0.0, 0.0, 0.0), []
    for i in range(90):
        t = i / 30
        pos = np.array([max(3.0 - speed * t, stop), y])
        tracks = tracker.update([person(pos, pose, keypoints=False)], CAM, odom(stamp=t), t)
        out.append((pos, tracks[0].position, person(pos, pose, keypoints=False).box))
    return out


def test_edge_measurement_keeps_a_person_cut_by_the_image_side_near():
    edge = _approach_then_stand(WidthTrackerConfig())
    paper = _approach_then_stand(WidthTrackerConfig(observation=WidthObservationConfig(side_cut="width")))
    pos, estimate, box = edge[-1]
    assert box[0] == 0.0 and box[2] < CAM.intrinsics.width  # her box is cut on the left only
    paper_range = np.linalg.norm(paper[-1][1])
    assert paper_range > np.linalg.norm(pos) + 0.2  # the truncated width reads her far
    cut = [(p, e) for p, e, b in edge if b[0] == 0.0]
    assert len(cut) > 30
    for p, e in cut:  # never farther than the truth by more than 10 cm, never inside min_range
        assert np.linalg.norm(e) < np.linalg.norm(p) + 0.1
        assert np.linalg.norm(e) >= 0.5 - 1e-6
    def inner_edge(xy):  # bearing of her right-hand silhouette edge, seen from the camera
        return math.atan2(xy[1], xy[0]) - math.asin(RADIUS / np.linalg.norm(xy))
    assert abs(inner_edge(estimate) - inner_edge(pos)) < math.radians(3)  # on the measured ray


def test_edge_measurement_resolves_on_the_locus_within_its_bounds():
    pose = Pose2D(0.0, 0.0, 0.0)
    truth = np.array([0.9, 0.45])
    det = person(truth, pose, keypoints=False)
    assert det.box[0] == 0.0
    m = measure_detection_box(det.box, CAM, pose, WidthObservationConfig())
    assert isinstance(m, EdgeMeasurement) and m.max_range > np.linalg.norm(truth) + 0.1
    at_truth = m.at(truth)  # the locus passes through her centre
    np.testing.assert_allclose(at_truth.position, truth, atol=0.03)
    far = m.at(np.array([3.0, 1.5]))  # a prediction beyond the bound is pulled to it
    assert np.linalg.norm(far.position - m.origin) == pytest.approx(m.max_range)
    near = m.at(np.array([0.1, 0.0]))  # and one inside the robot is pushed out to min_range
    assert np.linalg.norm(near.position - m.origin) == pytest.approx(0.5)
    assert np.linalg.eigvalsh(at_truth.cov).max() > 10 * np.linalg.eigvalsh(far.cov).max()
    whole = measure_detection_box(person((2.0, 0.0), pose).box, CAM, pose, WidthObservationConfig())
    assert not isinstance(whole, EdgeMeasurement)


def test_a_box_cut_by_the_image_side_neither_starts_a_track_nor_revives_a_coasting_one():
    pose = Pose2D(0.0, 0.0, 0.0)
    cut = person((0.9, 0.45), pose, keypoints=False)
    assert cut.box[0] == 0.0
    assert WidthTracker().update([cut], CAM, odom(), 0.0) == []  # no measured range to start from
    tracker = WidthTracker()
    for i in range(10):  # tracked in full view, 1.0 m ahead
        tracker.update([person((1.0, 0.1), pose, keypoints=False)], CAM, odom(stamp=i / 30), i / 30)
    late = tracker.update([cut], CAM, odom(stamp=0.7), 0.7)  # 0.4 s unseen: beyond edge_continuation
    assert [t.detection_index for t in late] == [None]
    soon = WidthTracker()
    for i in range(10):
        soon.update([person((1.0, 0.1), pose, keypoints=False)], CAM, odom(stamp=i / 30), i / 30)
    assert [t.detection_index for t in soon.update([cut], CAM, odom(stamp=0.4), 0.4)] == [0]


def test_a_sliver_at_the_image_side_gives_no_measurement():
    pose, cfg = Pose2D(0.0, 0.0, 0.0), WidthObservationConfig()
    width = CAM.intrinsics.width
    assert measure_detection_box(np.array([width - 6.0, 40, width, 300]), CAM, pose, cfg) is None
    assert isinstance(measure_detection_box(np.array([width - 60.0, 40, width, 300]), CAM, pose, cfg),
                      EdgeMeasurement)


def test_a_box_partly_hidden_by_a_nearer_persons_box_measures_only_its_own_edge():
    pose, cfg = Pose2D(0.0, 0.0, 0.0), WidthObservationConfig(occluder_cut=True)
    her = np.array([300.0, 20, 380, 330])  # 80 px: her visible part
    nearer = np.array([340.0, 0, 600, 360])  # a wider box covers her right edge by 40 px
    m = measure_detection_box(her, CAM, pose, cfg, nearer[None])
    assert isinstance(m, EdgeMeasurement) and m.side == -1  # only her left edge (clockwise of it: her body)
    alone = measure_detection_box(her, CAM, pose, cfg)
    assert isinstance(alone, GroundMeasurement)
    assert m.max_range == pytest.approx(float(np.hypot(*(alone.position - m.origin))), rel=0.05)
    # both edges inside wider boxes: no edge of hers is seen, no measurement
    assert measure_detection_box(her, CAM, pose, cfg, np.array([[200.0, 0, 560, 360]])) is None
    # one edge behind a nearer person, the other cut by the image side: nothing either
    assert measure_detection_box(np.array([0.0, 20, 80, 330]), CAM, pose, cfg, np.array([[50.0, 0, 300, 360]])) is None
    # neighbours whose boxes touch by a few px, or a narrower box over hers, change nothing
    touching = np.array([[375.0, 0, 600, 360], [320.0, 100, 360, 200]])
    assert isinstance(measure_detection_box(her, CAM, pose, cfg, touching), GroundMeasurement)
    # off (the default), and under side_cut: width (the paper's), every such box measures its width
    for plain in (WidthObservationConfig(), WidthObservationConfig(occluder_cut=True, side_cut="width")):
        assert isinstance(measure_detection_box(her, CAM, pose, plain, nearer[None]), GroundMeasurement)
