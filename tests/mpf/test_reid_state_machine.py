"""The Re-ID state machine, with a scripted classifier and with GRR / CCF end to end."""
import dataclasses

import numpy as np
import pytest

from mpf.reid.candidate import Candidate
from mpf.reid.grr import GrrClassifier, GrrConfig
from mpf.reid.state_machine import ReidState, ReidStateMachine, StateMachineConfig
from mpf.reid.variants import KOIDE_STATE_MACHINE, build_reid, reid_config_for

PAPER = StateMachineConfig()


class ScriptedClassifier:
    """Scores are read from the candidates: appearance = [score]; records updates."""

    def __init__(self):
        self.updates = []

    def features(self, candidates, image_height):
        return np.array([[float(c.appearance[0]), c.track_id] for c in candidates])

    def update(self, positives, negatives):
        self.updates.append((sorted(positives[:, 1].astype(int)), sorted(negatives[:, 1].astype(int))))

    def score(self, features):
        return features[:, 0]


def scripted(score, track_id, x=2.0, y=0.0):
    return Candidate(track_id, np.array([0.0, 0.0, 100.0, 300.0]), np.array([x, y]), np.array([score]))


def machine(cfg=PAPER):
    made = []

    def factory(rng):
        made.append(ScriptedClassifier())
        return made[-1]
    return ReidStateMachine(cfg, factory, np.random.default_rng(0)), made


def run_to_tracking(sm, target=1):
    for _ in range(PAPER.initial_training_frames):
        out = sm.step([scripted(0.9, target, x=1.5), scripted(0.1, 2, x=3.0)], 720)
    assert out.state is ReidState.TRACKING and out.target_id == target


def test_initial_pick_and_five_training_frames():
    sm, made = machine()
    assert sm.step([], 720).state is ReidState.INITIAL
    states = []
    for _ in range(5):
        out = sm.step([scripted(0.9, 4, x=3.0), scripted(0.9, 7, x=1.2, y=0.4), scripted(0.1, 9, x=2.0)], 720)
        states.append(out.state)
        assert out.target_id == 7 and out.target_score == 0.9 and set(out.scores) == {4, 7, 9}
    assert states == [ReidState.INITIAL_TRAINING] * 4 + [ReidState.TRACKING]
    assert made[0].updates == [([7], [4, 9])] * 5


def test_target_lost_during_initial_training_restarts_with_a_new_classifier():
    sm, made = machine()
    sm.step([scripted(0.9, 1, x=1.0), scripted(0.1, 2, x=3.0)], 720)
    out = sm.step([scripted(0.1, 2, x=3.0)], 720)
    assert out.state is ReidState.INITIAL and out.target_id is None
    out = sm.step([scripted(0.1, 2, x=3.0)], 720)
    assert out.state is ReidState.INITIAL_TRAINING and out.target_id == 2
    assert len(made) == 2 and made[1].updates == [([2], [])]


def test_tracking_updates_only_with_a_confident_target_and_switches_on_low_score():
    sm, made = machine()
    run_to_tracking(sm)
    made[0].updates.clear()
    out = sm.step([scripted(0.5, 1), scripted(0.2, 2), scripted(0.3, 3)], 720)
    assert out.state is ReidState.TRACKING and out.target_score == 0.5
    assert made[0].updates == [([1], [2, 3])]
    out = sm.step([scripted(0.34, 1), scripted(0.2, 2)], 720)
    assert out.state is ReidState.REID and out.target_id is None and out.scores == {1: 0.34, 2: 0.2}
    assert len(made[0].updates) == 1


def test_tracking_switches_to_reid_when_the_target_track_is_lost():
    sm, _ = machine()
    run_to_tracking(sm)
    out = sm.step([scripted(0.9, 2)], 720)
    assert out.state is ReidState.REID and out.target_id is None
    sm2, _ = machine()
    run_to_tracking(sm2)
    assert sm2.step([], 720).state is ReidState.REID


def reid_scores(sm, scores, track_id=5):
    """Feed one candidate with the given score per frame; returns the outputs."""
    return [sm.step([scripted(s, track_id), scripted(0.1, 2)], 720) for s in scores]


def lost_machine(cfg=PAPER):
    sm, made = machine(cfg)
    run_to_tracking(sm)
    sm.step([scripted(0.1, 2)], 720)  # target gone -> REID
    made[0].updates.clear()
    return sm, made


def test_reid_needs_n_id_consecutive_frames():
    sm, made = lost_machine()
    outs = reid_scores(sm, [0.7] * 5)
    assert [o.state for o in outs] == [ReidState.REID] * 4 + [ReidState.TRACKING]
    assert outs[-1].target_id == 5 and outs[-1].target_score == 0.7
    assert made[0].updates == []  # no learning while re-identifying


def test_broken_streak_resets_the_count_unlike_the_reference_code():
    pattern = [0.7] * 4 + [0.5] + [0.7] * 4  # 8 frames >= delta_id, never 5 in a row
    sm, _ = lost_machine()
    outs = reid_scores(sm, pattern)
    assert all(o.state is ReidState.REID for o in outs)
    assert reid_scores(sm, [0.7])[0].state is ReidState.TRACKING  # the 5th in a row
    reference = dataclasses.replace(PAPER, id_count="cumulative")
    sm_ref, _ = lost_machine(reference)
    outs_ref = reid_scores(sm_ref, pattern)
    assert outs_ref[5].state is ReidState.TRACKING and outs_ref[5].target_id == 5  # accepted early


def test_absence_breaks_the_streak():
    sm, _ = lost_machine()
    reid_scores(sm, [0.7] * 4)
    sm.step([scripted(0.1, 2)], 720)  # candidate 5 occluded for a frame
    outs = reid_scores(sm, [0.7] * 4)
    assert all(o.state is ReidState.REID for o in outs)


def test_best_of_several_qualifying_candidates_wins():
    sm, _ = lost_machine()
    for _ in range(5):
        out = sm.step([scripted(0.7, 5), scripted(0.8, 6), scripted(0.1, 2)], 720)
    assert out.state is ReidState.TRACKING and out.target_id == 6


def test_koide_thresholds_are_just_a_config():
    cfg = dataclasses.replace(KOIDE_STATE_MACHINE, initial=PAPER.initial, initial_training_frames=5)
    sm, made = machine(cfg)
    run_to_tracking(sm)
    made[0].updates.clear()
    out = sm.step([scripted(0.05, 1), scripted(0.1, 2)], 720)  # between -0.1 and 0.1
    assert out.state is ReidState.TRACKING and made[0].updates == []
    assert sm.step([scripted(-0.2, 1)], 720).state is ReidState.REID
    outs = reid_scores(sm, [0.15] * 5)
    assert outs[-1].state is ReidState.TRACKING


# --- GRR on synthetic descriptors --------------------------------------------------------

DIM = 64


def unit(v):
    return v / np.linalg.norm(v)


def orthonormal(rng, n):
    """n orthonormal (DIM,) cluster centres."""
    return np.linalg.qr(rng.standard_normal((DIM, n)))[0].T


def draw(rng, centre, noise=0.35):
    """A float32 unit descriptor around ``centre`` (noise 0.35: cosine to centre ~0.94)."""
    return unit(centre + noise * rng.standard_normal(DIM) / np.sqrt(DIM)).astype(np.float32)


def person(track_id, descriptor, x, y=0.0):
    """Candidate at (x, y) m with a 0.55 m x 1.7 m box as a 918 px focal camera sees it."""
    h, w = 918 * 1.7 / x, 918 * 0.55 / x
    return Candidate(track_id, np.array([640 - w / 2, 360 - h / 2, 640 + w / 2, 360 + h / 2]),
                     np.array([x, y]), descriptor)


@pytest.mark.parametrize("similarity", [0.0, 0.5, 0.7])
def test_grr_separates_the_target_from_a_distractor_cluster(similarity):
    world = np.random.default_rng(10)
    a, b = orthonormal(world, 2)
    target_c, other_c = a, unit(similarity * a + np.sqrt(1 - similarity ** 2) * b)
    clf = GrrClassifier(GrrConfig(), np.random.default_rng(11))
    for t in range(30):
        frame = [person(1, draw(world, target_c), 2.0 + 0.02 * t), person(2, draw(world, other_c), 3.0, 0.8)]
        features = clf.features(frame, 720)
        clf.update(features[:1], features[1:])
    scores = np.array([clf.score(clf.features([person(1, draw(world, target_c), 2.3),
                                               person(2, draw(world, other_c), 3.0, 0.8)], 720))
                       for _ in range(20)])
    assert scores[:, 0].min() >= PAPER.id_threshold
    assert scores[:, 1].max() < PAPER.switch_threshold


def drift_episode(variant, seed):
    """Target looks like A (40 frames), drifts to B (60), stays B (80: GRR_ST_64's 64
    positives are all B then), is occluded (30 frames) and comes back as a new track
    looking like A again (30 frames); a distractor D is always visible. A, B, D are
    orthogonal clusters. Returns the outputs of the return."""
    world = np.random.default_rng(100 + seed)
    a, b, d = orthonormal(world, 3)
    sm = build_reid(reid_config_for(variant), np.random.default_rng(seed))
    outs = []
    for t in range(240):
        frame = [person(2, draw(world, d), 3.0, 0.8)]
        x = 2.0 + 0.5 * np.sin(t / 7.0)
        if t < 100:
            blend = min(max((t - 40) / 60.0, 0.0), 1.0)
            frame.insert(0, person(1, draw(world, unit((1 - blend) * a + blend * b)), x))
        elif 180 <= t < 210:
            pass  # occluded
        elif t >= 210:
            frame.insert(0, person(7, draw(world, a), x))
        else:
            frame.insert(0, person(1, draw(world, b), x))
        outs.append(sm.step(frame, 720))
    assert outs[179].state is ReidState.TRACKING and outs[179].target_id == 1
    assert all(o.state is ReidState.REID for o in outs[181:210])  # never takes the distractor
    return outs[210:]


@pytest.mark.parametrize("seed", [0, 1])
def test_long_term_samples_re_identify_an_old_appearance(seed):
    slt = drift_episode("GRR_SLT_64", seed)
    st = drift_episode("GRR_ST_64", seed)
    slt_found = [k for k, o in enumerate(slt) if o.target_id == 7]
    assert slt_found and slt_found[0] == PAPER.id_frames - 1  # re-identified as soon as allowed
    assert all(o.target_id is None for o in st)
    st_scores = np.array([o.scores[7] for o in st])
    slt_scores = np.array([o.scores[7] for o in slt])
    assert st_scores.max() < PAPER.id_threshold
    assert slt_scores.mean() > st_scores.mean() + 0.25


def episode(variant, seed):
    """A short scene: target (cluster A / bright CCF region), distractor, the target hidden
    for 8 frames and back under a new track id."""
    world = np.random.default_rng(3)
    a, b = orthonormal(world, 2)

    def look(is_target):
        if not variant.startswith("CCF"):
            return draw(world, a if is_target else b)
        maps = world.uniform(0, 120, (3, 16, 8))
        maps[1, 2:9, 1:6] += 90 * is_target
        return maps.astype(np.uint8)

    sm = build_reid(reid_config_for(variant), np.random.default_rng(seed))
    outs = []
    for t in range(40):
        frame = [person(2, look(False), 3.5, 1.0)]
        if not 20 <= t < 28:
            frame.insert(0, person(1 if t < 20 else 3, look(True), 3.0))
        outs.append(sm.step(frame, 720))
    return outs


@pytest.mark.parametrize("variant", ["GRR_SLT_8", "GRR_ST_32", "CCF_32"])
def test_same_seed_gives_identical_outputs(variant):
    first, again = episode(variant, 5), episode(variant, 5)
    assert first == again
    assert first[19].state is ReidState.TRACKING and first[-1].target_id == 3  # re-identified
    if variant != "GRR_ST_32":  # the random parts (long-term draw once |LT| > N/2, boosting) follow the seed
        other = episode(variant, 6)
        assert [o.scores for o in other] != [o.scores for o in first]
