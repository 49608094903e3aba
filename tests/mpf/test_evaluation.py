"""Precision, average precision, distance bins and the result file, on hand-made frames."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from mpf.evaluation.distance import bin_summary, distance_bins
from mpf.evaluation.identity import identify
from mpf.evaluation.openloop import FrameResult, SharedAppearance
from mpf.evaluation.precision import average_precision, centre_error, paper_threshold, precision_curve
from mpf.evaluation.report import (FRAME_COLUMNS, P50_KEY, PAPER_KEY, centre_errors, frame_csv, result_text, table,
                                   variant_metrics)


def box(x1, y1, x2, y2):
    return np.array([x1, y1, x2, y2], float)


# (estimate, truth): centre errors 50, miss, correct "no target", false report, 5
FRAMES = [(box(30, 40, 40, 50), box(0, 0, 10, 10)),
          (None, box(0, 0, 10, 10)),
          (None, None),
          (box(0, 0, 10, 10), None),
          (box(103, 104, 123, 144), box(100, 100, 120, 140))]


def results(frames=FRAMES):
    return [FrameResult(i, 0.1 * i, est, truth, True, False, None) for i, (est, truth) in enumerate(frames)]


def test_centre_error_rules():
    assert [centre_error(e, t) for e, t in FRAMES] == [50.0, math.inf, 0.0, math.inf, 5.0]


def test_precision_matches_the_hand_computed_example():
    curve = precision_curve(centre_errors(results()))
    assert curve[50] == pytest.approx(3 / 5)       # 50 px is within 50 px
    assert curve[49] == pytest.approx(2 / 5)
    assert curve[4] == curve[0] == pytest.approx(1 / 5)  # only the correct "no target" frame
    assert curve[100] == pytest.approx(3 / 5)      # misses and false reports never count
    # mean over 1..100 px: 4 thresholds at 0.2, 45 at 0.4, 51 at 0.6
    assert average_precision(curve) == pytest.approx((4 * 0.2 + 45 * 0.4 + 51 * 0.6) / 100)


def test_the_paper_threshold_scales_with_the_image_width():
    assert paper_threshold(1280) == 50 and paper_threshold(640) == 25 and paper_threshold(848) == 33.125


def test_metrics_and_table_give_precision_at_the_paper_threshold_beside_50_px():
    run = SimpleNamespace(results=results(), stage_ms={"detect": [], "track": [1.0]}, rejected_detections=0,
                          pipeline=SimpleNamespace(skipped_frames=0))
    m = variant_metrics(run, [2.0], 640)
    assert m[P50_KEY] == pytest.approx(3 / 5) and m[PAPER_KEY] == pytest.approx(2 / 5)  # errors 0 and 5 within 25 px
    assert variant_metrics(run, [2.0], 1280)[PAPER_KEY] == m[P50_KEY]
    assert variant_metrics(run, [2.0], 848)[PAPER_KEY] == pytest.approx(2 / 5)  # 33.1 px: not the 50 px frame
    lines = table({"paper_threshold_px": 25.0, "variants": {"X": m}}).splitlines()
    assert lines[0].split()[:5] == ["variant", "P@50px", "%", "P@25px", "(paper's"]
    assert lines[1].split()[:4] == ["X", "60.0", "40.0", f"{100 * m['average_precision']:.1f}"]


def test_frames_without_ground_truth_are_not_scored():
    frames = results() + [FrameResult(5, 0.5, None, None, False, False, None)]
    assert len(centre_errors(frames)) == 5


def test_result_file_has_one_line_per_frame_with_zeros_where_no_target():
    frames = [FrameResult(0, 0.0, box(10.26, 20, 50.5, 120), None, True, False, None),
              FrameResult(2, 0.2, None, None, True, False, None)]
    assert result_text(frames, 4).splitlines() == ["0 10.3 20.0 40.2 100.0", "1 0 0 0 0", "2 0 0 0 0", "3 0 0 0 0"]


def test_distance_errors_are_binned_by_whole_metres_of_the_true_distance():
    bins = distance_bins([(0.7, 0.9), (1.5, 1.4), (1.2, 1.5), (6.99, 6.0)])
    assert sorted(bins) == [0, 1, 6]
    summary = bin_summary(bins)
    assert summary["1-2"] == {"frames": 2, "median_m": pytest.approx(0.2), "mean_m": pytest.approx(0.2),
                              "max_m": pytest.approx(0.3)}
    assert summary["6-7"]["max_m"] == pytest.approx(0.99)


def test_identity_needs_enough_overlap():
    boxes = [box(0, 0, 10, 10), None, box(100, 0, 140, 100)]
    assert identify(box(102, 2, 142, 98), boxes) == 2
    assert identify(box(50, 0, 60, 10), boxes) is None and identify(None, boxes) is None


def test_frame_csv_scores_the_frames_with_ground_truth():
    frames = results() + [FrameResult(5, 0.5, None, None, False, False, None),
                          FrameResult(6, 0.6, box(0, 0, 10, 10), box(0, 0, 10, 10), True, True, (2.0, 2.25))]
    lines = frame_csv(frames).splitlines()
    assert lines[0] == ",".join(FRAME_COLUMNS) and len(lines) == 1 + 6  # frame 5 has no ground truth
    assert lines[2] == "1,0.1000,1,0,0,inf,,"
    assert lines[4] == "3,0.3000,0,1,0,inf,,"
    assert lines[6] == "6,0.6000,1,1,1,0.00,2.0000,2.2500"


def test_shared_appearance_computes_each_box_once_per_frame_and_settings():
    calls = []

    class FakePipeline:
        def __init__(self, classifier):
            self.cfg = SimpleNamespace(reid=SimpleNamespace(classifier=classifier), ccf_maps="maps", features="mnv2")

        def _appearance(self, image, boxes):
            calls.append((self.cfg.reid.classifier, len(boxes)))
            return [f"{self.cfg.reid.classifier}:{b[0]:.0f}" for b in boxes]

    shared = SharedAppearance()
    grr, grr2, ccf = FakePipeline("ridge"), FakePipeline("ridge"), FakePipeline("ccf")
    for p in (grr, grr2, ccf):
        shared.attach(p)
    boxes = np.array([box(1, 0, 5, 9), box(7, 0, 9, 9)])
    shared.new_frame()
    assert grr._appearance(None, boxes) == ["ridge:1", "ridge:7"]
    assert grr2._appearance(None, boxes[1:]) == ["ridge:7"]
    assert ccf._appearance(None, boxes[:1]) == ["ccf:1"]
    assert calls == [("ridge", 2), ("ccf", 1)]
    shared.new_frame()
    grr2._appearance(None, boxes[:1])
    assert calls[-1] == ("ridge", 1)
