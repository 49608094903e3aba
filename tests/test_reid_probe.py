"""experiments.reid_probe's account of a loss, on hand-made probe records."""
from types import SimpleNamespace

import numpy as np

from experiments.reid_probe import DescriptorProbe, report
from sim.humans.config import Appearance


def test_report_names_the_loss_the_person_taken_and_their_similarity_to_her():
    world = SimpleNamespace(names=["her", "him"], target_index=0)
    probe = DescriptorProbe.__new__(DescriptorProbe)
    probe.world = world
    her, him = np.array([1.0, 0.0]), np.array([0.6, 0.8])
    probe.views = [(1.0, 0, her), (1.5, 0, her), (1.0, 1, np.array([0.0, 1.0])), (3.2, 1, him)]
    probe.frames = [(1.0, "TRACKING", 0, {0: 0.9, 1: 0.1}), (3.0, "REID", None, {1: 0.7}),
                    (3.2, "REID", None, {1: 0.75}), (3.4, "TRACKING", 1, {1: 0.8})]
    text = report(probe, {"her": Appearance(top="red"), "him": Appearance(top="blue")}, window=2.0)
    assert "lost at 3.00 s; the Re-ID then took him at 3.40 s" in text
    assert "her 2 descriptors" in text and "last seen (1.50 s)" in text
    row = next(line for line in text.splitlines() if line.startswith("| him"))
    assert "| 0.600 / 0.600 | 0.800 | 0.70 / 0.80 |" in row
    assert "not in view" in next(line for line in text.splitlines() if line.startswith("| her"))


def test_report_says_when_the_target_was_never_lost():
    probe = DescriptorProbe.__new__(DescriptorProbe)
    probe.world = SimpleNamespace(names=["her"], target_index=0)
    probe.views, probe.frames = [], [(0.0, "TRACKING", 0, {0: 1.0})]
    assert "never lost" in report(probe, {}, window=2.0)
