"""The at-fault rule of contacts with people (sim/contacts.py), on constructed ticks and
in a MuJoCo world."""
import numpy as np
import pytest

from mpf.types import Command, Pose2D
from sim.contacts import ContactLog
from sim.metrics import FollowMetrics
from sim.scenario import load_scenario, resolve_scenario
from sim.world import World
from tests.sim import scenes

ROBOT = Pose2D(0.0, 0.0, 0.0)
HER = np.array([[0.45, 0.0]])  # 0.45 m ahead of base_link


def onset(ticks, person_v=(0.0, 0.0)):
    """The contact of a log fed ``ticks`` = [(t, robot_v, command_v)], touching at the last."""
    log = ContactLog(["her"])
    for i, (t, v, command) in enumerate(ticks):
        log.on_tick(t, ROBOT, v, command, HER, np.array([person_v]), {0} if i == len(ticks) - 1 else set())
    (contact,) = log.contacts
    return contact


@pytest.mark.parametrize("case, ticks, person_v, at_fault", [
    ("robot drives into a standing person", [(0.0, 0.5, 0.5), (0.02, 0.5, 0.5)], (0.0, 0.0), True),
    ("person walks into a standing robot", [(0.0, 0.0, 0.0), (0.02, 0.0, 0.0)], (-1.2, 0.0), False),
    ("robot backs away while she hits it", [(0.0, -0.3, -0.3), (0.02, -0.3, -0.3)], (-1.2, 0.0), False),
    ("commanded toward her 0.1 s ago, still slow", [(0.9, 0.0, 0.4)] + [(0.92 + 0.02 * k, 0.05, 0.0)
                                                                        for k in range(5)], (0.0, 0.0), True),
    ("commanded toward her 0.24 s ago, slow since", [(0.76, 0.0, 0.4)] + [(0.78 + 0.02 * k, 0.05, 0.0)
                                                                         for k in range(12)], (0.0, 0.0), False),
])
def test_at_fault_rule(case, ticks, person_v, at_fault):
    contact = onset(ticks, person_v)
    assert contact.at_fault is at_fault, case
    assert contact.robot_toward_mps == pytest.approx(ticks[-2][1])  # the approach: the tick before
    assert contact.person_toward_mps == pytest.approx(-person_v[0])


def test_a_contact_counts_once_per_onset_and_per_person():
    log = ContactLog(["a", "b"])
    xy, still = np.array([[0.45, 0.0], [0.0, 0.45]]), np.zeros((2, 2))
    for t, touching in enumerate([set(), {0}, {0}, {0, 1}, set(), {1}]):
        log.on_tick(0.02 * t, ROBOT, 0.0, 0.0, xy, still, touching)
    summary = log.summary()
    assert summary["collisions"] == 3 and summary["at_fault_collisions"] == 0
    assert summary["collisions_by_person"] == {"a": 1, "b": 2}
    assert [c["person"] for c in summary["contacts"]] == ["a", "b", "b"]


@pytest.mark.parametrize("drive, bystander, at_fault", [
    (0.4, scenes.person("bystander", 1.2, 0.0, 3.1416), 1),  # the robot drives into her
    (0.0, scenes.person("bystander", 2.5, 0.0, 3.1416, path=[{"to": [-2.0, 0.0], "speed": 1.0}]), 0),  # she walks in
])
def test_mujoco_contact_is_judged_by_who_moved(tmp_path, drive, bystander, at_fault):
    data = scenes.scenario([scenes.person("walker", 8.0, 3.0), bystander], target="walker")
    scenario, source = load_scenario(str(scenes.write(tmp_path, data)))
    world = World(resolve_scenario(scenario, 0), source, 0)
    metrics = FollowMetrics(follow_distance=1.5, names=tuple(world.names))
    command = Command(drive, 0.0)
    while world.time < 3.0 and not metrics.contacts.contacts:
        world.robot.command(command, world.time)
        world.update_people()
        world.robot.control_step(world.time)
        world.step(10)
        metrics.on_tick(world, command)
    summary = metrics.summary()
    assert summary["collisions"] == 1 and summary["at_fault_collisions"] == at_fault
    assert summary["collisions_by_person"] == {"bystander": 1}
    assert (summary["contacts"][0]["robot_toward_mps"] > 0.1) == bool(at_fault)
