"""The scenario's ``detector:`` section: the oracle detector's noise model.

Pixel sizes are given for a 360 px tall image and scale with the image height (the
D435i's 640x360 mode is the reference). Probabilities and rates are per frame.
"""
from __future__ import annotations

from dataclasses import dataclass, field

REFERENCE_HEIGHT_PX = 360
"""Image height (px) at which the pixel sizes of DetectorNoise are given."""


def px_scale(image_height: int) -> float:
    """Factor from DetectorNoise pixel sizes to an image ``image_height`` px tall."""
    return image_height / REFERENCE_HEIGHT_PX


@dataclass(frozen=True)
class DetectorNoise:
    """What a real CNN person detector (YOLOX-s class person) gets wrong.

    Miss probability of a detectable person with unoccluded fraction f (visible share of
    the body's in-image silhouette) and visible box
    height h (px, scaled to the image):
        p_miss = clip(miss_base + miss_occlusion * (1 - f)^2 + miss_small * s, 0, 1),
        s = clip((small_height_px - h) / (small_height_px - min_height_px), 0, 1).
    Score of a true detection, badness b = max(occlusion o, s), o = (1 - f) / (1 - min_visible_fraction) with f the unoccluded fraction:
        score = clip(score_max - (score_max - score_min) * b + score_std * N(0, 1), 0, 1),
    then detections with score <= score_threshold are dropped.
    """

    min_visible_fraction: float = field(default=0.15, metadata=dict(
        doc="a person whose in-image silhouette is less visible than this (occlusion) is never detected", range=(0.0, 1.0)))
    min_height_px: float = field(default=20.0, metadata=dict(
        doc="a person whose visible box is shorter than this is never detected (at 360 px image height)",
        unit="px", range=(0.0, 1000.0)))
    small_height_px: float = field(default=48.0, metadata=dict(
        doc="below this visible box height misses grow and scores fall (at 360 px image height)",
        unit="px", range=(0.0, 1000.0)))
    miss_base: float = field(default=0.02, metadata=dict(
        doc="miss probability of a fully visible, large person", range=(0.0, 1.0)))
    miss_occlusion: float = field(default=0.5, metadata=dict(
        doc="miss probability added times (1 - unoccluded fraction)^2", range=(0.0, 1.0)))
    miss_small: float = field(default=0.4, metadata=dict(
        doc="miss probability added at min_height_px, falling linearly to 0 at small_height_px",
        range=(0.0, 1.0)))
    jitter: float = field(default=0.03, metadata=dict(
        doc="std of each box edge's Gaussian error, as a fraction of box width (u edges) or height (v edges)",
        range=(0.0, 0.5)))
    extend_occluded: float = field(default=0.25, metadata=dict(
        doc="share of the way a box is blended from the visible toward the unoccluded extent "
            "(only where the frame truth gives the unoccluded box)", range=(0.0, 1.0)))
    merge_iou: float = field(default=0.5, metadata=dict(
        doc="two detectable people whose visible boxes overlap by at least this IoU may merge",
        range=(0.0, 1.0)))
    merge_prob: float = field(default=0.5, metadata=dict(
        doc="probability that such a pair gives one union box instead of two", range=(0.0, 1.0)))
    false_positive_rate: float = field(default=0.02, metadata=dict(
        doc="mean of the Poisson number of false boxes per frame", range=(0.0, 10.0)))
    fp_height_px: tuple[float, float] = field(default=(40.0, 300.0), metadata=dict(
        doc="false box height range, uniform (at 360 px image height)", unit="px", range=(2.0, 2000.0)))
    fp_aspect: tuple[float, float] = field(default=(2.0, 3.0), metadata=dict(
        doc="false box height / width range, uniform", range=(0.5, 10.0)))
    fp_score: tuple[float, float] = field(default=(0.7, 0.85), metadata=dict(
        doc="false box score range, uniform", range=(0.0, 1.0)))
    fp_max_overlap: float = field(default=0.1, metadata=dict(
        doc="largest share of a false box's pixels that may belong to people", range=(0.0, 1.0)))
    score_max: float = field(default=0.95, metadata=dict(
        doc="mean score of a fully visible, large person", range=(0.0, 1.0)))
    score_min: float = field(default=0.72, metadata=dict(
        doc="mean score at the detectability limits (occlusion or size)", range=(0.0, 1.0)))
    score_std: float = field(default=0.03, metadata=dict(
        doc="std of the Gaussian score noise of true detections", range=(0.0, 0.5)))
    score_threshold: float = field(default=0.7, metadata=dict(
        doc="detections scoring at or below this are dropped (the pipeline's YOLOX threshold)",
        range=(0.0, 1.0)))
    keypoint_jitter: float = field(default=2.0, metadata=dict(
        doc="std of the Gaussian error of each keypoint coordinate", unit="px", range=(0.0, 50.0)))
    keypoint_search_px: int = field(default=2, metadata=dict(
        doc="a keypoint is visible when its person's label lies within this many pixels of it",
        unit="px", range=(0, 20)))

    def __post_init__(self):
        for name in ("fp_height_px", "fp_aspect", "fp_score"):
            lo, hi = getattr(self, name)
            if not lo <= hi:
                raise ValueError(f"{name}: range [{lo}, {hi}] is inverted; need lo <= hi")
        if self.score_min > self.score_max:
            raise ValueError(f"score_min: {self.score_min} exceeds score_max {self.score_max}")

    @classmethod
    def perfect(cls) -> "DetectorNoise":
        """Every error off: boxes are the visible boxes, score 1, no misses, merges or false
        boxes, exact keypoints. The detectability limits keep their defaults."""
        return cls(miss_base=0.0, miss_occlusion=0.0, miss_small=0.0, jitter=0.0,
                   extend_occluded=0.0, merge_prob=0.0, false_positive_rate=0.0,
                   score_max=1.0, score_min=1.0, score_std=0.0, keypoint_jitter=0.0)
