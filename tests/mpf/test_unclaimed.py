"""Points for the speed caps from detections no confirmed track took (mpf.tracker.unclaimed)."""
import math

import numpy as np

from mpf.controller.follow import FollowConfig, FollowController
from mpf.controller.steering import Steering
from mpf.tracker.unclaimed import floor_range, unclaimed_points
from mpf.tracker.width_model import WidthObservationConfig
from mpf.types import Odometry, Pose2D, TargetEstimate
from tests.mpf.test_tracker import CAM, person

POSE = Pose2D(0.0, 0.0, 0.0)
CFG = WidthObservationConfig()


def test_floor_range_is_the_ground_plane_distance_of_a_pixel_row():
    k = CAM.intrinsics
    for v in (200.0, 300.0, 359.0):
        assert math.isclose(floor_range(CAM, k.cx, v), 0.88 * k.fy / (v - k.cy), rel_tol=1e-9)
    assert floor_range(CAM, k.cx, k.cy - 10.0) is None  # above the horizon


def test_an_uncut_box_gives_its_width_range_position():
    points = unclaimed_points([person((3.0, 0.2), POSE)], [], CAM, POSE, CFG)
    assert len(points) == 1
    np.testing.assert_allclose(points[0], [3.0, 0.2], atol=0.05)


def test_a_box_cut_by_the_image_side_with_its_feet_below_the_image_spans_its_locus():
    """A man 0.9 m ahead and 0.45 m to the right: his box is cut by the image's right side and
    his feet are below it, so he may stand anywhere from the near bound to the nearest floor
    in view; the points reach into the robot's lane within 1 m."""
    det = person((0.9, -0.45), POSE)
    k = CAM.intrinsics
    assert det.box[2] >= k.width - 1 and det.box[3] >= k.height - 1
    points = np.array(unclaimed_points([det], [], CAM, POSE, CFG))
    assert len(points) > 1
    near = points[np.argmin(points[:, 0])]
    assert near[0] < 1.0 and abs(near[1]) < 0.55
    assert np.all(np.hypot(points[:, 0] - 0.0, points[:, 1]) <= floor_range(CAM, det.box[0], k.height) + 0.5)


def test_a_box_overlapping_the_targets_is_left_out():
    det = person((3.0, 0.2), POSE)
    assert unclaimed_points([det], [], CAM, POSE, CFG, target_box=det.box) == []


def test_sighted_points_cap_the_speed_as_standing_people():
    """The target 4 m ahead would have the robot drive; a sighted point 0.8 m ahead in the
    lane stops it (the cap of the other people, taken as standing)."""
    steering = Steering(FollowController(FollowConfig()))
    steering.target = TargetEstimate(0.0, 1, np.array([4.0, 0.0]), np.zeros(2), np.zeros(4), 1.0)
    odom = Odometry(0.0, POSE, 0.0, 0.0)
    free = [steering.command(0.05 * i, odom).v for i in range(1, 20)]
    steering.controller.reset()
    steering.sighted = [(0.8, 0.1)]
    capped = [steering.command(0.05 * i, odom).v for i in range(1, 20)]
    assert max(free) > 0.3 and max(capped) == 0.0
