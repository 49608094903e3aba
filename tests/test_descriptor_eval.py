"""experiments.descriptor_eval's breakdown of the independent band by crop condition."""
import numpy as np

from experiments.descriptor_eval import by_condition


def test_conditions_split_the_queries_and_the_clean_row_also_cleans_the_gallery():
    # identities 0 and 1, two crops each; crop 3 (identity 1) is cut by the image side and
    # looks like identity 0, so it ranks above identity 1's other crop for query 2
    features = np.array([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0]])
    labels = np.array([0, 0, 1, 1])
    meta = {"unoccluded": np.array([1.0, 1.0, 1.0, 1.0]), "side_cut": np.array([False, False, False, True])}
    out = by_condition(features, labels, meta, np.ones(4, bool))
    assert out["cut by the image side"][0] == 0.25
    assert out["clean"][0] == 0.75
    assert out["occluded"][0] == 0.0 and np.isnan(out["occluded"][1])
    assert np.isclose(out["clean"][1], (1.0 + 1.0 + 1.0 / 3.0) / 3.0)  # query 2 finds crop 3 last
    assert np.isclose(out["cut by the image side"][1], 1.0 / 3.0)
    assert np.isclose(out["every crop"][1], (1.0 + 1.0 + 1.0 / 3.0 + 1.0 / 3.0) / 4.0)
    # the clean gallery has no second crop of identity 1: only queries 0 and 1 count
    assert out["clean vs clean gallery"] == (0.75, 1.0)
