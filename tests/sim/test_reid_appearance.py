"""GRR on rendered people: the classifier tells people apart by what they wear.

The target (yellow top, denim) walks 2-2.8 m in front of the standing robot and another
person (dark grey top, black trousers, 12 cm taller) 3.6-4.4 m away; their boxes come
from segmentation and their descriptors from the default extractor. Then the target's
track passes to him (as when he stops in the line of sight and walks on): his
appearance, her box and position. Box size and distance separate them while both are
seen, so a classifier that learnt those instead of appearance keeps scoring the track
as hers.
"""
from __future__ import annotations

import numpy as np
import pytest

from mpf.perception.features import FeatureConfig, make_feature_extractor
from mpf.reid.candidate import Candidate
from mpf.reid.state_machine import ReidState, StateMachineConfig
from mpf.reid.variants import build_reid, reid_config_for
from sim.backend import SimRobot
from sim.scenario import load_scenario, resolve_scenario
from sim.world import World
from tests.sim import scenes

BOTH_FRAMES = 40
"""Frames in which both are seen as separate tracks before the pass."""


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    """Per frame: ((4,) box, (D,) descriptor, (2,) position) of her and of him."""
    her = scenes.person("her", 2.0, -0.4, height=1.65,
                        appearance={"top": "yellow", "bottom": "denim"},
                        path=[{"to": [2.8, -0.4], "speed": 0.6}, {"to": [2.0, -0.4], "speed": 0.6},
                              {"to": [2.8, -0.4], "speed": 0.6}])
    him = scenes.person("him", 4.4, 0.7, yaw=3.14, height=1.77,
                        appearance={"top": "dark_grey", "bottom": "black"},
                        path=[{"to": [3.6, 0.7], "speed": 0.6}, {"to": [4.4, 0.7], "speed": 0.6},
                              {"to": [3.6, 0.7], "speed": 0.6}])
    data = scenes.scenario([her, him], duration=4.0)
    scenario, source = load_scenario(str(scenes.write(tmp_path_factory.mktemp("reid"), data)))
    robot = SimRobot(World(resolve_scenario(scenario, 0), source, 0), seed=0, duration=4.0)
    extractor = make_feature_extractor(FeatureConfig())
    frames = []
    while robot.next_frame() is not None:
        for capture in robot.drain_captures():
            boxes = [p.view.box for p in capture.people]
            if any(b is None for b in boxes):
                continue
            boxes = np.stack(boxes).astype(float)
            positions = [np.array([p.pose.x, p.pose.y]) for p in capture.people]
            frames.append(list(zip(boxes, extractor.extract(capture.image, boxes), positions)))
    robot.close()
    assert len(frames) >= BOTH_FRAMES + 10
    return frames


def candidate(track_id, box, descriptor, position):
    return Candidate(track_id, box, position, descriptor)


def test_a_track_passing_to_someone_dressed_differently_goes_to_reid(rendered):
    sm = build_reid(reid_config_for("GRR_SLT_64"), np.random.default_rng(0))
    for her, him in rendered[:BOTH_FRAMES]:
        out = sm.step([candidate(1, *her), candidate(2, *him)], 360)
    assert out.state is ReidState.TRACKING and out.target_id == 1
    his_rows, states, scores = [], [], []
    for her, him in rendered[BOTH_FRAMES:BOTH_FRAMES + 5]:
        # her track now follows him, with her box size and distance
        out = sm.step([candidate(1, her[0], him[1], her[2])], 360)
        his_rows.append(him[1])
        states.append(out.state)
        scores.append(round(out.scores[1], 3))
    assert ReidState.REID in states, (states, scores)
    switch = states.index(ReidState.REID)
    assert scores[switch] < StateMachineConfig().switch_threshold
    learnt = np.concatenate([np.stack(sm.classifier.positives.short_term),
                             np.stack(sm.classifier.positives.long_term)])[:, :len(his_rows[0])]
    assert not any(np.allclose(row, his) for row in learnt for his in his_rows)
