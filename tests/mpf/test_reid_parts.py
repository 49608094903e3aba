"""Re-ID building blocks: sample features, ridge, sample sets, CCF boosting, variants."""
import numpy as np
import pytest

from mpf import configio
from mpf.reid.boosting import BoostingConfig, OnlineBoosting
from mpf.reid.candidate import Candidate
from mpf.reid.ccf import CcfClassifier, CcfConfig
from mpf.reid.ccf_features import integral_images, rectangle_means
from mpf.reid.grr import GrrClassifier, GrrConfig
from mpf.reid.initial_target import InitialTargetConfig, pick_initial_target
from mpf.reid.naive_bayes import GaussianNaiveBayes
from mpf.reid.ridge import RidgeConfig, RidgeRegressor
from mpf.reid.sample_features import sample_features
from mpf.reid.sample_sets import ClassSampleSet, SampleSetConfig, novelty_scores
from mpf.reid.variants import KOIDE_STATE_MACHINE, ReidConfig, reid_config_for


def candidate(track_id, appearance, box=(100.0, 50.0, 200.0, 350.0), position=(3.0, 0.0)):
    return Candidate(track_id, np.array(box), np.array(position), np.asarray(appearance))


# --- sample features -------------------------------------------------------------------

def test_sample_features_follow_the_reference_formula():
    desc = np.array([0.6, 0.8], dtype=np.float32)
    got = sample_features([candidate(1, desc, box=(10, 20, 110, 380), position=(3.0, 4.0))], 720)
    # h = 360 px, w = 100 px, distance 5 m
    np.testing.assert_allclose(got[0], [0.6, 0.8, 360 / 720, min(3.6 / 5, 1), 1.0], rtol=1e-6)
    far_thin = sample_features([candidate(1, desc, box=(0, 0, 10, 100), position=(9.0, 0.0))], 720)
    assert far_thin[0, -2] == 1.0 and far_thin[0, -1] == 1.0  # both cues clip at 1


def test_sample_features_do_not_depend_on_resolution():
    desc = np.ones(4) / 2
    full = sample_features([candidate(1, desc, box=(100, 60, 300, 660))], 720)
    half = sample_features([candidate(1, desc, box=(50, 30, 150, 330))], 360)
    np.testing.assert_allclose(full, half)


# --- ridge -----------------------------------------------------------------------------

@pytest.mark.parametrize("n, d", [(40, 10), (10, 40)])  # primal and dual branches
def test_ridge_matches_direct_least_squares(n, d):
    rng = np.random.default_rng(0)
    x, y = rng.standard_normal((n, d)), rng.standard_normal(n)
    alpha = 1.0
    model = RidgeRegressor(RidgeConfig(alpha=alpha))
    model.fit(x, y)
    # min ||y - X w - b||^2 + alpha ||w||^2 as one least-squares problem in (w, b)
    design = np.block([[x, np.ones((n, 1))], [np.sqrt(alpha) * np.eye(d), np.zeros((d, 1))]])
    target = np.concatenate([y, np.zeros(d)])
    wb = np.linalg.lstsq(design, target, rcond=None)[0]
    probe = rng.standard_normal((5, d))
    np.testing.assert_allclose(model.predict(probe), probe @ wb[:d] + wb[d], atol=1e-9)


def test_ridge_rejects_non_positive_alpha_via_config():
    with pytest.raises(configio.ConfigError, match="alpha"):
        configio.load(RidgeConfig, {"alpha": 0.0}, "test.yaml")


# --- sample sets -----------------------------------------------------------------------

def rows(rng, n, dim=8):
    """n random samples: unit descriptors plus cues (height, aspect, distance) in [0, 1]."""
    desc = rng.standard_normal((n, dim))
    desc /= np.linalg.norm(desc, axis=1, keepdims=True)
    return np.concatenate([desc, rng.uniform(0, 1, (n, 3))], axis=1)


def test_short_term_only_set_is_a_fifo_of_n():
    """GRR_ST_N keeps the latest N samples per class (the reference's RRClassifier)."""
    samples = ClassSampleSet(SampleSetConfig(size=16, long_term=False), np.random.default_rng(0))
    data = rows(np.random.default_rng(1), 20)
    for row in data:
        samples.add(row[None])
    assert len(samples.short_term) == 16
    assert len(samples.long_term) == 0
    np.testing.assert_array_equal(samples.training_set(), data[-16:])


def test_long_term_set_holds_at_most_4n_and_drops_the_oldest():
    samples = ClassSampleSet(SampleSetConfig(size=8, novelty_threshold=0.0), np.random.default_rng(0))
    data = rows(np.random.default_rng(2), 50)  # random rows: every one but the first is novel
    for row in data:
        samples.add(row[None])
    assert len(samples.short_term) == 4
    assert len(samples.long_term) == 32
    np.testing.assert_array_equal(np.stack(samples.long_term), data[-32:])


def test_novelty_score_compares_cues_with_the_references_mean():
    sample = np.array([[1.0, 0.0, 0.5, 0.2, 0.4]])
    refs = np.array([[0.0, 1.0, 0.5, 0.2, 0.4],   # cosine distance 1, same cues
                     [1.0, 0.0, 0.7, 0.6, 0.0]])  # cosine distance 0
    got = novelty_scores(sample, refs, (0.3, 0.2, 0.3, 0.2))
    # mean cosine distance 0.5; cue means (0.6, 0.4, 0.2): |differences| (0.1, 0.2, 0.2)
    expected = 0.3 * 0.5 + 0.2 * 0.1 + 0.3 * 0.2 + 0.2 * 0.2
    np.testing.assert_allclose(got, [expected])
    # symmetric spread around the sample: the mean of differences (0.2) would admit it
    spread = np.array([[1.0, 0.0, 0.3, 0.2, 0.4], [1.0, 0.0, 0.7, 0.2, 0.4]])
    np.testing.assert_allclose(novelty_scores(sample, spread, (0.3, 0.2, 0.3, 0.2)), [0.0], atol=1e-12)


def test_long_term_entry_compares_with_the_last_four_training_samples():
    samples = ClassSampleSet(SampleSetConfig(size=16), np.random.default_rng(0))
    base = np.zeros(11)
    base[0], base[-3:] = 1.0, (0.5, 0.2, 0.4)
    samples.add(base[None])  # the very first sample has no reference: it does not enter
    assert len(samples.long_term) == 0
    samples.add(np.repeat(base[None], 4, axis=0))  # identical to the references: novelty 0
    assert len(samples.long_term) == 0
    slightly = base.copy()
    slightly[-3] += 0.09  # novelty 0.2 * 0.09 = 0.018 <= 0.02
    samples.add(slightly[None])
    assert len(samples.long_term) == 0
    moved = base.copy()
    moved[-1] += 0.2  # distance cue 0.2 from the references' mean: novelty 0.04
    samples.add(moved[None])
    assert len(samples.long_term) == 1
    # within one frame each sample is compared with those before it: four copies of
    # `moved` against [base, base, slightly, moved], [base, slightly, moved, moved], ...
    # score 0.0345, 0.0245, 0.0145, 0: the first two enter
    samples.add(np.repeat(moved[None], 4, axis=0))
    assert len(samples.long_term) == 3
    samples.add(base[None])  # the last four are all `moved` now: `base` is novel (0.04)
    assert len(samples.long_term) == 4


def test_slt_training_set_replays_the_oldest_long_term_entries_at_the_reference_rate():
    """N = 8: short-term 4; long-term 32; replay int(4 / 28 * min(|LT|, 28)) of the oldest 28."""
    cfg = SampleSetConfig(size=8, novelty_threshold=0.0)
    samples = ClassSampleSet(cfg, np.random.default_rng(4))
    data = rows(np.random.default_rng(3), 100)
    for k, row in enumerate(data):
        samples.add(row[None])
        lt = len(samples.long_term)
        replayed = int(4 / 28 * min(lt, 28)) if lt > 4 else 0
        train = samples.training_set()
        assert len(train) == replayed + min(4, k + 1)
        np.testing.assert_array_equal(train[replayed:], np.stack(samples.short_term))
        oldest = np.stack(samples.long_term)[:28] if lt else np.zeros((0, 11))
        assert all(any(np.array_equal(d, p) for p in oldest) for d in train[:replayed])
        assert len({d.tobytes() for d in train[:replayed]}) == replayed  # without replacement
    assert replayed == 4
    newest = np.stack(samples.long_term)[-4:]
    assert not any(np.array_equal(d, p) for d in samples.training_set()[:4] for p in newest)


def test_training_set_is_redrawn_only_when_its_class_gets_samples():
    samples = ClassSampleSet(SampleSetConfig(size=8, novelty_threshold=0.0), np.random.default_rng(5))
    for row in rows(np.random.default_rng(6), 40):
        samples.add(row[None])
    first = samples.training_set()
    samples.add(np.zeros((0, 11)))
    np.testing.assert_array_equal(samples.training_set(), first)


def test_grr_fits_and_scores_the_descriptor_alone():
    """Two people with the same descriptor but different box size and distance score alike."""
    world = np.random.default_rng(7)
    target_desc, other_desc = rows(world, 2, dim=16)[:, :16]
    clf = GrrClassifier(GrrConfig(), np.random.default_rng(8))
    for _ in range(10):
        frame = [candidate(1, target_desc + 0.01 * world.standard_normal(16), box=(100, 0, 200, 300),
                           position=(1.0, 0.0)),
                 candidate(2, other_desc + 0.01 * world.standard_normal(16), box=(300, 60, 340, 160),
                           position=(5.0, 1.0))]
        features = clf.features(frame, 360)
        clf.update(features[:1], features[1:])
    swapped = [candidate(3, target_desc, box=(300, 60, 340, 160), position=(5.0, 1.0)),
               candidate(4, other_desc, box=(100, 0, 200, 300), position=(1.0, 0.0))]
    scores = clf.score(clf.features(swapped, 360))
    assert scores[0] > 0.8 and scores[1] < 0.2


# --- initial target --------------------------------------------------------------------

def test_initial_target_rules():
    near_side = candidate(1, [1.0], position=(1.0, 0.5))
    far_centre = candidate(2, [1.0], position=(2.5, 0.1))
    farther = candidate(3, [1.0], position=(3.5, -0.1))
    assert pick_initial_target([far_centre, near_side], InitialTargetConfig()).track_id == 1
    code = InitialTargetConfig(max_lateral_if_several=0.2)
    assert pick_initial_target([far_centre, near_side], code).track_id == 2
    assert pick_initial_target([near_side], code).track_id == 1  # alone: not skipped
    koide = KOIDE_STATE_MACHINE.initial  # x <= 4 m and |y| <= x, closest first, no lower bound
    assert pick_initial_target([near_side, far_centre, farther], koide).track_id == 1
    wide = candidate(4, [1.0], position=(2.2, 2.3))  # |y| > x
    assert pick_initial_target([wide, farther], koide).track_id == 3
    diagonal = candidate(5, [1.0], position=(2.0, 2.0))  # |y| = x: accepted
    assert pick_initial_target([diagonal, farther], koide).track_id == 5
    beyond = candidate(6, [1.0], position=(4.2, 0.0))  # x > 4 m
    assert pick_initial_target([beyond], koide) is None
    assert pick_initial_target([candidate(7, [1.0], position=(0.6, -0.2))], koide).track_id == 7


# --- CCF -------------------------------------------------------------------------------

def test_rectangle_means_equal_direct_means():
    rng = np.random.default_rng(5)
    maps = rng.integers(0, 256, size=(3, 4, 20, 10)).astype(np.uint8)
    rects = np.array([[0.1, 0.2, 0.3, 0.5], [0.5, 0.5, 0.5, 0.5]])
    got = rectangle_means(integral_images(maps), np.array([2, 0]), rects)
    np.testing.assert_allclose(got[:, 0], maps[:, 2, 4:14, 1:4].mean(axis=(1, 2)))
    np.testing.assert_allclose(got[:, 1], maps[:, 0, 10:20, 5:10].mean(axis=(1, 2)))


def ccf_map(rng, target):
    """(4, 24, 12) uint8 noise; target maps are brighter in one region of channel 1."""
    m = rng.uniform(0, 120, size=(4, 24, 12))
    if target:
        m[1, 4:14, 2:10] += 80
    return m.astype(np.uint8)


def test_online_boosting_weights_follow_grabner_and_bischof():
    cfg = BoostingConfig(selectors=2, weak_per_selector=3, replace_probability=0.0)
    boost = OnlineBoosting(cfg, 2, np.random.default_rng(0))
    sample = integral_images(np.full((1, 2, 8, 6), 50.0))[0]
    boost.update(sample, True, [(sample, True)])
    # only positives seen: every weak classifier is right; errors start from 1 / (1 + 1)
    np.testing.assert_allclose(boost.correct[0], 2.0)
    e0 = 1.0 / 3.0
    np.testing.assert_allclose(boost.alpha[0], 0.5 * np.log((1 - e0) / e0))
    importance = 1.0 / (2.0 * (1.0 - e0))  # the chosen one was right: 0.75
    np.testing.assert_allclose(boost.correct[1], 1.0 + importance)
    e1 = 1.0 / (2.0 + importance)
    np.testing.assert_allclose(boost.alpha[1], 0.5 * np.log((1 - e1) / e1))
    bound = 2 * 0.5 * np.log(0.95 / 0.05)
    expected = 2.0 / (1.0 + np.exp(-3.0 * (boost.alpha[0] + boost.alpha[1]) / bound)) - 1.0
    np.testing.assert_allclose(boost.confidence(sample[None]), [expected])


def test_naive_bayes_update_and_refit_agree_and_pick_the_nearer_class():
    rng = np.random.default_rng(3)
    values = np.concatenate([rng.normal(10.0, 1.0, 20), rng.normal(30.0, 2.0, 20)])
    labels = [True] * 20 + [False] * 20
    online, batch = GaussianNaiveBayes((2,)), GaussianNaiveBayes((2,))
    for value, positive in zip(values, labels):
        online.update(0, np.array(value), positive, 1.0)
    batch.refit((1,), list(values), labels)
    for state in ("mean", "var", "p", "prior"):
        np.testing.assert_allclose(getattr(online, state)[0], getattr(batch, state)[1])
    assert abs(online.mean[0, 1] - 10.0) < 1.5 and abs(online.mean[0, 0] - 30.0) < 2.5
    np.testing.assert_array_equal(online.predict(0, np.array([9.0, 14.0, 27.0, 35.0])), [1, 1, -1, -1])


def test_online_boosting_disables_a_selector_worse_than_chance():
    cfg = BoostingConfig(selectors=2, weak_per_selector=3, replace_probability=0.0)
    boost = OnlineBoosting(cfg, 1, np.random.default_rng(0))
    sample = integral_images(np.full((1, 1, 8, 6), 50.0))[0]
    boost.wrong[0] = 10.0  # every weak classifier of selector 0 has been mostly wrong
    rects = boost.rects.copy()
    boost.update(sample, True, [(sample, True)])
    assert boost.best[0] == -1 and boost.alpha[0] == 0.0
    assert np.sum(np.any(boost.rects[0] != rects[0], axis=1)) == 1  # its worst one replaced
    assert np.all(boost.correct[1] == 1.0)  # the sample went no further
    np.testing.assert_allclose(boost.confidence(sample[None]), [0.0])


def test_online_boosting_replaces_the_worst_weak_classifier():
    cfg = BoostingConfig(selectors=1, weak_per_selector=4, replace_probability=1.0)
    boost = OnlineBoosting(cfg, 3, np.random.default_rng(1))
    rng = np.random.default_rng(2)
    memory = [(integral_images(rng.uniform(0, 255, (1, 3, 8, 6)))[0], k % 2 == 0) for k in range(6)]
    for integral, positive in memory:
        before = boost.rects.copy()
        boost.update(integral, positive, memory)
        changed = np.flatnonzero(np.any(boost.rects[0] != before[0], axis=1))
        assert len(changed) == 1 and changed[0] != boost.best[0]
        assert boost.correct[0, changed[0]] == boost.wrong[0, changed[0]] == 1.0


def test_ccf_boosting_learns_a_map_pattern():
    world = np.random.default_rng(6)
    clf = CcfClassifier(CcfConfig(size=32), np.random.default_rng(7))
    for _ in range(15):
        frame = [candidate(1, ccf_map(world, True))] + [candidate(i, ccf_map(world, False)) for i in (2, 3)]
        features = clf.features(frame, 720)
        clf.update(features[:1], features[1:])
    probe = [candidate(i, ccf_map(world, i < 10)) for i in range(20)]
    scores = clf.score(clf.features(probe, 720))
    assert np.all(np.abs(scores) < 1.0)
    assert scores[:10].min() > 0.1 > -0.1 > scores[10:].max()


def test_ccf_confidence_stays_inside_minus_one_one():
    world = np.random.default_rng(8)
    clf = CcfClassifier(CcfConfig(), np.random.default_rng(9))
    const = np.full((2, 8, 6), 200, dtype=np.uint8)
    for _ in range(30):  # perfectly separable: the votes saturate
        features = clf.features([candidate(1, const), candidate(2, np.zeros_like(const))], 720)
        clf.update(features[:1], features[1:])
    scores = clf.score(clf.features([candidate(1, const), candidate(2, np.zeros_like(const))], 720))
    assert -1.0 < scores[1] < -0.5 and 0.5 < scores[0] < 1.0
    noise = [candidate(i, world.integers(0, 256, (2, 8, 6))) for i in range(10)]
    noisy = clf.score(clf.features(noise, 720))
    assert np.all(np.abs(noisy) < 1.0)


def test_ccf_rejects_maps_of_different_shapes():
    clf = CcfClassifier(CcfConfig(), np.random.default_rng(0))
    with pytest.raises(ValueError, match="one shape"):
        clf.features([candidate(1, np.zeros((2, 8, 6))), candidate(2, np.zeros((2, 8, 7)))], 720)


# --- variants --------------------------------------------------------------------------

def test_variant_names_map_to_configs():
    slt = reid_config_for("GRR_SLT_64")
    assert slt == ReidConfig()  # the default is the paper's system
    st = reid_config_for("GRR_ST_16")
    assert st.classifier == "grr" and st.grr.samples.size == 16 and not st.grr.samples.long_term
    assert st.state_machine.switch_threshold == 0.35 and st.state_machine.id_threshold == 0.60
    ccf = reid_config_for("CCF_128")
    assert ccf.classifier == "ccf" and ccf.ccf.size == 128
    assert ccf.state_machine == KOIDE_STATE_MACHINE
    assert (KOIDE_STATE_MACHINE.switch_threshold, KOIDE_STATE_MACHINE.update_threshold,
            KOIDE_STATE_MACHINE.id_threshold, KOIDE_STATE_MACHINE.initial_training_frames) == (-0.1, 0.1, 0.1, 10)


@pytest.mark.parametrize("name", ["GRR_64", "GRR_ST_", "GRR_ST_15", "CCF_0", "ccf_32", "GRR_SLT_64x"])
def test_bad_variant_names_are_rejected_with_the_forms(name):
    with pytest.raises(ValueError) as info:
        reid_config_for(name)
    message = str(info.value)
    assert "\n" not in message and "GRR_ST_<N>" in message and "CCF_<N>" in message


def test_reid_config_loads_from_yaml_mapping():
    cfg = configio.load(ReidConfig, {"classifier": "ccf", "ccf": {"size": 16},
                                     "state_machine": {"id_count": "cumulative"}}, "reid.yaml")
    assert cfg.ccf.size == 16 and cfg.state_machine.id_count == "cumulative"
    with pytest.raises(configio.ConfigError, match="grr.samples: size N must be even"):
        configio.load(ReidConfig, {"grr": {"samples": {"size": 15}}}, "reid.yaml")
    with pytest.raises(configio.ConfigError, match="update_threshold"):
        configio.load(ReidConfig, {"state_machine": {"update_threshold": 0.1}}, "reid.yaml")
