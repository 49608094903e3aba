import math

import numpy as np
import pytest

from mpf.camera import (D435I_COLOR_640x360, CameraModel, CameraMount, d435i_intrinsics)


def test_colour_fov_is_the_colour_sensors_not_the_depth_one():
    k = D435I_COLOR_640x360
    assert math.degrees(k.hfov) == pytest.approx(69.4, abs=0.5)
    assert math.degrees(k.vfov) == pytest.approx(42.5, abs=0.5)


def test_scaled_intrinsics_keep_the_field_of_view():
    k = d435i_intrinsics(960, 540)
    assert k.fx == pytest.approx(918.6 * 0.75)
    assert k.hfov == pytest.approx(D435I_COLOR_640x360.hfov, rel=0.01)
    with pytest.raises(ValueError, match="not 16:9"):
        d435i_intrinsics(640, 480)


def test_projection_matches_pinhole_and_round_trips():
    cam = CameraModel(D435I_COLOR_640x360, CameraMount(x=0.1, z=0.88, pitch=0.1))
    points = np.array([[3.0, 0.5, 1.2], [1.0, -0.3, 0.2], [6.0, 1.0, 0.0]])
    uv, depth = cam.project(points)
    opt = cam.base_to_optical(points)
    k = cam.intrinsics
    assert np.allclose(uv[:, 0], k.fx * opt[:, 0] / opt[:, 2] + k.cx)
    assert np.allclose(cam.optical_to_base(opt), points)
    # a point straight ahead at camera height on an unpitched camera lands on (cx, cy)
    level = CameraModel(k, CameraMount(z=0.88))
    uv0, z0 = level.project(np.array([[4.0, 0.0, 0.88]]))
    assert np.allclose(uv0, [[k.cx, k.cy]]) and z0[0] == pytest.approx(4.0)
    # left of the robot is left in the image; up is up
    uv1, _ = level.project(np.array([[4.0, 1.0, 1.5]]))
    assert uv1[0, 0] < k.cx and uv1[0, 1] < k.cy


def test_points_behind_the_camera_do_not_project():
    cam = CameraModel(D435I_COLOR_640x360, CameraMount())
    uv, depth = cam.project(np.array([[-1.0, 0.0, 0.88]]))
    assert depth[0] < 0 and np.isnan(uv).all()
