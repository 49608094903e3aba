"""CCF channel maps (substitute filter bank): format, determinism, filter properties."""
from __future__ import annotations

import numpy as np
import pytest

from mpf.perception.ccf import CcfConfig, ccf_maps, layer1_filters, layer2_filters


@pytest.fixture(scope="module")
def scene() -> np.ndarray:
    rng = np.random.default_rng(3)
    image = np.full((360, 640, 3), 90, dtype=np.uint8)
    image[:, 320:] = rng.integers(0, 256, (360, 320, 3))
    return image


BOXES = np.array([[10.0, 20.0, 110.0, 300.0], [400.0, 30.0, 480.0, 330.0], [-30.0, 200.0, 50.0, 420.0]])


def test_format_is_list_of_uint8_maps(scene):
    maps = ccf_maps(scene, BOXES)
    assert isinstance(maps, list) and len(maps) == 3
    for m in maps:
        assert m.shape == (10, 64, 32) and m.dtype == np.uint8
    assert ccf_maps(scene, BOXES[:0]) == []
    assert ccf_maps(scene, BOXES[:1], CcfConfig(crop_size=(32, 64)))[0].shape == (10, 32, 16)


def test_uniform_crop_gives_flat_maps_and_texture_does_not(scene):
    flat, textured = ccf_maps(scene, BOXES[:2])
    assert (flat == flat[:, :1, :1]).all()
    assert textured.std(axis=(1, 2)).min() > 3.0
    assert ((textured == 0) | (textured == 255)).mean() < 0.01  # default gain rarely saturates


def test_deterministic_and_seeded(scene):
    a = ccf_maps(scene, BOXES)
    b = ccf_maps(scene, BOXES)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    c = ccf_maps(scene, BOXES, CcfConfig(seed=1))
    assert not np.array_equal(a[1], c[1])


def test_filter_responses_are_bounded():
    l1, l2 = layer1_filters(), layer2_filters(0)
    assert l1.shape == (10, 3, 5, 5) and l2.shape == (10, 10, 5, 5)
    # largest response to inputs in [0, 1] is the sum of positive weights: at most 1
    assert np.clip(l1, 0, None).sum(axis=(1, 2, 3)).max() <= 1.0 + 1e-6
    np.testing.assert_allclose(l1[5:].sum(axis=(1, 2, 3)), 0.0, atol=1e-6)  # edges: zero mean
    np.testing.assert_allclose(np.abs(l2).sum(axis=(1, 2, 3)), 1.0, atol=1e-5)
    with pytest.raises(ValueError):
        l1[0, 0, 0, 0] = 1.0  # cached banks are read-only
    with pytest.raises(ValueError, match="even"):
        CcfConfig(crop_size=(63, 128))
