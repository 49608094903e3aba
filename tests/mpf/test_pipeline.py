"""The composed pipeline: variants, configs, bad frames and detections, and the
robot-side package's independence from the simulator."""
import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from mpf.camera import D435I_COLOR_640x360, CameraModel, CameraMount
from mpf.configio import ConfigError
from mpf.controller.follow import FollowConfig, FollowController, TargetInBase
from mpf.perception.features import FeatureConfig
from mpf.pipeline import PipelineConfig, build_pipeline, sanitize
from mpf.safety import SafetyConfig
from mpf.types import Detection, Frame, Odometry, Pose2D
from mpf.variants import load_pipeline_config, variant_config

CAMERA = CameraModel(D435I_COLOR_640x360, CameraMount(z=0.88))


def frame(t: float, image=None) -> Frame:
    if image is None:
        image = np.zeros((360, 640, 3), np.uint8)
    return Frame(image, t, int(t * 15), CAMERA, Odometry(t, Pose2D(0.0, 0.0, 0.0), 0.0, 0.0))



def box_at(distance, lateral=0.0):
    uv, _ = CAMERA.project(np.array([[distance, lateral + 0.275, 1.6], [distance, lateral - 0.275, 0.1]]))
    return np.array([uv[0, 0], uv[0, 1], uv[1, 0], uv[1, 1]])


def fast_config(**changes) -> PipelineConfig:
    cfg = dataclasses.replace(variant_config("WIDTH_GRR"), features=FeatureConfig(kind="color_histogram"))
    return dataclasses.replace(cfg, **changes)


@pytest.mark.parametrize("name, tracker, classifier, size, long_term", [
    ("WIDTH_GRR", "width", "grr", 64, True), ("GRR_ST_32", "width", "grr", 32, False),
    ("GRR_SLT_16", "width", "grr", 16, True), ("WIDTH_CCF", "width", "ccf", None, None),
    ("HEIGHT_CCF", "height", "ccf", None, None), ("CCF_128", "width", "ccf", None, None)])
def test_variant_names_build_the_papers_configurations(name, tracker, classifier, size, long_term):
    cfg = variant_config(name)
    assert (cfg.tracker, cfg.reid.classifier) == (tracker, classifier)
    if size is not None:
        assert cfg.reid.grr.samples.size == size and cfg.reid.grr.samples.long_term is long_term
    else:
        assert cfg.reid.state_machine.switch_threshold == -0.1  # Koide's Re-ID logic


@pytest.mark.parametrize("name", ["WIDTH", "GRR_SLT_63", "CCF_", "grr_slt_64", ""])
def test_unknown_variant_is_a_one_line_error_listing_the_forms(name):
    with pytest.raises(ConfigError, match="unknown variant .*allowed: WIDTH_GRR, WIDTH_CCF, HEIGHT_CCF"):
        variant_config(name)


def test_yaml_config_sets_any_field_over_a_variant(tmp_path):
    path = tmp_path / "p.yaml"
    path.write_text("variant: GRR_ST_32\ncontroller: {max_v: 0.5, reverse: true}\n"
                    "width_tracker: {observation: {real_width: 0.5}}\n")
    cfg = load_pipeline_config("WIDTH_GRR", path)
    assert cfg.reid.grr.samples.size == 32 and not cfg.reid.grr.samples.long_term
    assert cfg.controller.max_v == 0.5 and cfg.controller.reverse and cfg.controller.max_w is None
    assert cfg.width_tracker.observation.real_width == 0.5
    for text, message in [("controller: {max_v: 9}\n", "controller.max_v: 9.0 is out of range"),
                          ("controler: {}\n", "controler: unknown field"),
                          ("variant: NOPE\n", "variant: unknown variant 'NOPE'")]:
        path.write_text(text)
        with pytest.raises(ConfigError, match=message):
            load_pipeline_config("WIDTH_GRR", path)


def test_bad_detections_are_dropped_and_counted():
    good = Detection(np.array([100.0, 50.0, 200.0, 300.0]), 0.9)
    bad = [Detection(np.array([np.nan, 0, 10, 10]), 0.9), Detection(np.array([5.0, 5, 5.5, 50]), 0.9),
           Detection(np.array([0.0, 0, 10, 10]), float("inf")), Detection(np.array([1.0, 2.0]), 0.9)]
    kept = sanitize([good, *bad], 640, 360)
    assert len(kept) == 1 and np.array_equal(kept[0].box, good.box)
    clipped = sanitize([Detection(np.array([-20.0, -5, 700, 400]), 0.8)], 640, 360)
    assert clipped[0].box.tolist() == [0, 0, 640, 360]


def test_bad_frames_are_skipped_counted_and_stale_perception_stops_the_robot():
    box = box_at(2.5)
    pipe = build_pipeline(fast_config(), np.random.default_rng(0), SafetyConfig())
    t = 0.0
    for _ in range(45):  # 3 s of good frames: a target is selected and followed
        out = pipe.step(frame(t), [Detection(box.copy(), 0.9)], t + 0.066, frame(t).odom)
        t += 1 / 15
    assert out.target is not None and out.command.v > 0.1
    wrong = [np.zeros((360, 640), np.uint8), np.zeros((360, 640, 3), np.float32), np.zeros((100, 100, 3), np.uint8)]
    commands = []
    for k in range(30):  # 2 s of broken frames
        out = pipe.step(frame(t, wrong[k % 3]), [Detection(box.copy(), 0.9)], t + 0.066, frame(t).odom)
        assert out.skipped is not None
        commands.append((t + 0.066, out.command))
        t += 1 / 15
    assert pipe.skipped_frames == 30
    last_good = t - 30 / 15
    late = [c for when, c in commands if when - last_good > 0.5 + 1.0]  # 0.5 s stale + ramp down
    assert late and all(c.v == 0.0 and c.w == 0.0 for c in late)


@pytest.mark.parametrize("caps", [True, False])
def test_unclaimed_caps_stop_for_a_person_cut_by_the_image_side(caps):
    """A target followed 2.5 m ahead; a man steps in 0.9 m ahead from the right, his box cut
    by the image's side (such a box starts no track). With ``unclaimed_caps`` the robot stops
    for him within 1 s; without them it drives on."""
    pipe = build_pipeline(fast_config(unclaimed_caps=caps), np.random.default_rng(0), SafetyConfig())
    target, t = box_at(2.5), 0.0
    for _ in range(45):
        out = pipe.step(frame(t), [Detection(target.copy(), 0.9)], t + 0.066, frame(t).odom)
        t += 1 / 15
    assert out.command.v > 0.1
    cut = box_at(0.9, -0.45)
    cut = np.clip(cut, 0.0, [640.0, 360.0, 640.0, 360.0])
    assert cut[2] == 640.0
    for _ in range(15):
        out = pipe.step(frame(t), [Detection(target.copy(), 0.9), Detection(cut.copy(), 0.9)],
                        t + 0.066, frame(t).odom)
        t += 1 / 15
    assert (out.command.v == 0.0) == caps


LIMITS = FollowConfig(max_v=0.8, max_w=1.0, max_acc_v=1.0, max_acc_w=2.0, reverse=True)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(
    st.one_of(st.none(), st.floats(allow_nan=True, allow_infinity=True, width=32)),
    st.floats(allow_nan=True, allow_infinity=True, width=32),
    st.floats(allow_nan=True, allow_infinity=True, width=32),
    st.floats(0.0, 0.5)), min_size=1, max_size=40))
def test_controller_never_exceeds_its_limits_for_any_input(steps):
    ctl = FollowController(LIMITS)
    now, last = 0.0, None
    for stamp_offset, x, y, dt in steps:
        now += dt
        target = None if stamp_offset is None else TargetInBase(
            now - (abs(stamp_offset) if math.isfinite(stamp_offset) else 1e9), np.array([x, y]),
            np.array([x, -y]))
        cmd = ctl.step(now, target)
        assert math.isfinite(cmd.v) and math.isfinite(cmd.w)
        assert abs(cmd.v) <= 0.8 + 1e-9 and abs(cmd.w) <= 1.0 + 1e-9
        if last is not None:
            assert abs(cmd.v - last.v) <= 1.0 * dt + 1e-9 and abs(cmd.w - last.w) <= 2.0 * dt + 1e-9
        last = cmd


def test_the_robot_side_package_never_imports_the_simulator():
    code = ("import sys, mpf.pipeline, mpf.variants, mpf.cli, mpf.follow_loop, mpf.backends.ros.loop; "
            "bad = [m for m in sys.modules if m == 'mujoco' or m.startswith(('mujoco.', 'sim'))]; "
            "print(bad); sys.exit(1 if bad else 0)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_the_reference_codes_controller_is_available_as_a_config():
    from pathlib import Path

    from mpf.controller.follow import REFERENCE_CODE
    path = Path(__file__).parents[2] / "experiments" / "configs" / "reference_controller.yaml"
    assert load_pipeline_config("WIDTH_GRR", path).controller == REFERENCE_CODE
    ctl = FollowController(REFERENCE_CODE)
    for i in range(100):
        cmd = ctl.step(0.05 * i, TargetInBase(0.05 * i, np.array([3.0, 1.0])))
    assert cmd.v == pytest.approx(0.1) and cmd.w == pytest.approx(0.1 * math.atan2(1.0, 3.0))
