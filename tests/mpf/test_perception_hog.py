"""OpenCV HOG people detector on synthetic images (needs OpenCV 4: HOGDescriptor)."""
from __future__ import annotations

import cv2
import numpy as np
import pytest

from mpf.perception.detector import DetectorConfig, make_detector
from mpf.perception.hog import HogConfig, HogDetector

needs_hog = pytest.mark.skipif(not hasattr(cv2, "HOGDescriptor"),
                               reason=f"OpenCV {cv2.__version__} has no HOGDescriptor")


def _draw_person(image: np.ndarray, u: int, v: int, height: int, colour) -> tuple[float, float]:
    """Stick-and-block person figure, top of head at (u, v); returns its centre (u, v) px."""
    c, h = u, height
    cv2.circle(image, (c, v + int(0.07 * h)), int(0.065 * h), colour, -1)
    cv2.rectangle(image, (c - int(0.13 * h), v + int(0.14 * h)), (c + int(0.13 * h), v + int(0.55 * h)), colour, -1)
    for side in (-1, 1):
        cv2.line(image, (c + side * int(0.12 * h), v + int(0.16 * h)),
                 (c + side * int(0.17 * h), v + int(0.5 * h)), colour, int(0.05 * h))
        cv2.line(image, (c + side * int(0.06 * h), v + int(0.55 * h)),
                 (c + side * int(0.09 * h), v + h), colour, int(0.08 * h))
    return float(c), v + h / 2.0


@needs_hog
def test_finds_drawn_people_with_valid_boxes():
    image = np.full((360, 640, 3), 200, dtype=np.uint8)
    centres = [_draw_person(image, 144, 60, 220, (40, 40, 60)),
               _draw_person(image, 436, 100, 180, (90, 30, 30))]
    dets = make_detector(DetectorConfig(kind="hog")).detect(image)
    assert len(dets) == 2
    for det in dets:
        u0, v0, u1, v1 = det.box
        assert 0 <= u0 < u1 <= 640 and 0 <= v0 < v1 <= 360
        assert 0.5 <= det.score <= 1.0 and det.keypoints is None
    for cu, cv in centres:  # each figure lies inside exactly one box
        assert sum(d.box[0] < cu < d.box[2] and d.box[1] < cv < d.box[3] for d in dets) == 1


@needs_hog
def test_blank_image_gives_nothing():
    assert HogDetector(HogConfig()).detect(np.full((360, 640, 3), 128, dtype=np.uint8)) == []


def test_missing_hog_says_what_to_install(monkeypatch):
    monkeypatch.delattr(cv2, "HOGDescriptor", raising=False)
    with pytest.raises(ImportError, match="opencv-python-headless<5"):
        HogDetector(HogConfig())
