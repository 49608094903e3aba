"""experiments/scene_audit.py draws scenes the loader takes or refuses with one line."""
import yaml

from experiments.scene_audit import random_scene
from mpf.configio import ConfigError
from sim.kinematic import KinematicWorld
from sim.scenario import load_scenario, resolve_scenario


def test_drawn_scenes_are_repeatable_and_mostly_valid(tmp_path):
    assert random_scene(0, 3, True) == random_scene(0, 3, True) != random_scene(1, 3, True)
    built = 0
    for index in range(12):
        for extreme in (False, True):
            path = tmp_path / f"scene_{index}_{extreme}.yaml"
            path.write_text(yaml.safe_dump(random_scene(0, index, extreme), sort_keys=False))
            try:
                scenario, source = load_scenario(str(path))
                KinematicWorld(resolve_scenario(scenario, 0), source, 0)  # the geometry checks too
                built += 1
            except ConfigError as exc:
                assert str(exc).startswith(f"{path}: ") and "\n" not in str(exc)
    assert built >= 16  # of 24: a few waypoints land in furniture or a cut-in off the floor
