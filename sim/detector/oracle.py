"""OracleDetector: person detections from a frame's ground truth with a detector's errors.

Per frame, in this fixed order of draws from the generator:
1. people are detectable by visible fraction and visible box height (no draws);
2. merges: every pair of detectable people whose visible boxes have IoU >= merge_iou,
   strongest overlap first, gets one uniform draw; below merge_prob, and neither person
   merged yet, the pair becomes one union box;
3. each resulting box, in order of its first person, draws a uniform (miss), 1 + 4 + 6
   standard normals (score, edges, keypoints), whether or not it is missed;
4. false boxes (false_positives.false_boxes).
Then the score threshold applies and detections are sorted by left edge (then top).
"""
from __future__ import annotations

import numpy as np

from mpf.tracker.geometry import iou_matrix
from mpf.types import Detection
from sim.detector import model
from sim.detector.config import DetectorNoise, px_scale
from sim.detector.false_positives import false_boxes
from sim.detector.keypoints import observed_keypoints, person_shaped_keypoints
from sim.detector.truth import FrameTruth


class OracleDetector:
    """Simulated YOLOX-s person detector reading FrameTruth instead of pixels."""

    def __init__(self, cfg: DetectorNoise, rng: np.random.Generator):
        self.cfg = cfg
        self.rng = rng

    def detect(self, truth: FrameTruth) -> list[Detection]:
        """Detections of one frame: boxes [u_tl, v_tl, u_br, v_br] px, scores, keypoints."""
        scale = px_scale(truth.height)
        people = [k for k, view in enumerate(truth.views) if model.detectable(view, self.cfg, scale)]
        detections = []
        for group in self._merge_groups(truth, people):
            detection = self._true_detection(truth, group, scale)
            if detection is not None:
                detections.append(detection)
        for box, score in false_boxes(truth.labels, self.cfg, scale, self.rng):
            detections.append(Detection(box, score, person_shaped_keypoints(box)))
        kept = [d for d in detections if d.score > self.cfg.score_threshold]
        return sorted(kept, key=lambda d: (d.box[0], d.box[1]))

    def _merge_groups(self, truth: FrameTruth, people: list[int]) -> list[tuple[int, ...]]:
        """People (indices) grouped into one box each: pairs that merge, the rest alone."""
        if len(people) < 2:
            return [(k,) for k in people]
        iou = iou_matrix(np.array([truth.views[k].box for k in people]),
                         np.array([truth.views[k].box for k in people]))
        pairs = sorted((-iou[a, b], a, b) for a in range(len(people))
                       for b in range(a + 1, len(people)) if iou[a, b] >= self.cfg.merge_iou)
        draws = self.rng.random(len(pairs))
        partner: dict[int, int] = {}
        for (_, a, b), draw in zip(pairs, draws):
            if draw < self.cfg.merge_prob and a not in partner and b not in partner:
                partner[a], partner[b] = b, a
        groups = []
        for a in range(len(people)):
            b = partner.get(a, a)
            if b >= a:
                groups.append(tuple(people[i] for i in sorted({a, b})))
        return groups

    def _true_detection(self, truth: FrameTruth, group: tuple[int, ...],
                        scale: float) -> Detection | None:
        """One box for ``group`` (one person, or a merged pair), or None when missed."""
        cfg = self.cfg
        u_miss = self.rng.random()
        normals = self.rng.standard_normal(11)
        views = [truth.views[k] for k in group]
        if u_miss < min(model.miss_probability(v, cfg, scale) for v in views):
            return None
        full = truth.full_boxes or (None,) * len(truth.views)
        box = model.union_box([model.extend_toward(truth.views[k].box, full[k], cfg.extend_occluded,
                                                   truth.width, truth.height) for k in group])
        box = model.jittered_box(box, normals[1:5], cfg.jitter, truth.width, truth.height)
        score = max(model.mean_score(v, cfg, scale) for v in views) + cfg.score_std * normals[0]
        lead = max(group, key=lambda k: truth.views[k].pixels)
        keypoints = observed_keypoints(truth.keypoints[lead], truth.labels, lead,
                                       cfg.keypoint_search_px, cfg.keypoint_jitter,
                                       normals[5:].reshape(3, 2))
        return Detection(box, float(np.clip(score, 0.0, 1.0)), keypoints)
