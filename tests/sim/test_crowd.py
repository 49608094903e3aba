"""People who make way (react: social_force | orca, sim/humans/crowd.py) in the kinematic
and the MuJoCo world."""
import math

import pytest

from mpf.configio import ConfigError
from sim.kinematic import KinematicWorld
from sim.scenario import load_scenario, resolve_scenario
from sim.world import World
from tests.sim import scenes

REACTIONS = ("social_force", "orca")


def walk_through_robot(react: str) -> dict:
    """A scene where walker's script passes 0.15 m from the standing robot's centre at
    1 m/s, and another person comes the other way along nearly the same line. (Exactly
    through the centre, social force stands her still in front of the robot until the
    other breaks the symmetry: the model's known local minimum.)"""
    walker = scenes.person("walker", 3.0, 0.15, math.pi, react=react,
                           path=[{"to": [-3.0, 0.15], "speed": 1.0}, {"wait": 1.0}])
    other = scenes.person("other", -3.0, 0.05, 0.0, react=react, path=[{"to": [3.0, 0.05], "speed": 0.8}])
    target = scenes.person("target", 8.0, 5.0)
    return scenes.scenario([walker, other, target], target="target", duration=14.0)


def build(tmp_path, data, world_class):
    scenario, source = load_scenario(str(scenes.write(tmp_path, data)))
    return world_class(resolve_scenario(scenario, 0), source, 0)


def standing_robot(world, seconds: float):
    """Run ``world`` with the robot standing still; returns (the robot's contacts with
    people, the smallest person-person centre distance (m), the positions at the end)."""
    touched, closest = set(), math.inf
    while world.time < seconds - 1e-9:
        world.update_people()
        world.robot.control_step(world.time)
        world.step(10)
        touched |= world.touching()[0]
        xy = world.people_xy()
        if len(xy) > 1:
            closest = min(closest, math.dist(xy[0], xy[1]))
    return touched, closest, [tuple(map(float, p)) for p in world.people_xy()]


@pytest.mark.parametrize("react", REACTIONS)
def test_reacting_people_step_around_the_robot_and_each_other_and_keep_their_script(tmp_path, react):
    touched, closest, end = standing_robot(build(tmp_path, walk_through_robot(react), KinematicWorld), 14.0)
    assert touched == set()
    assert closest > 2 * 0.4 * 0.45  # the two capsules (radius 0.4 x shoulder width) never overlap
    assert math.dist(end[0], (-3.0, 0.15)) < 0.05 and math.dist(end[1], (3.0, 0.05)) < 0.05  # back on script


def test_scripted_people_walk_into_the_robot(tmp_path):
    touched, _, _ = standing_robot(build(tmp_path, walk_through_robot("none"), KinematicWorld), 9.0)
    assert touched == {0, 1}


@pytest.mark.parametrize("react", REACTIONS)
def test_reaction_is_deterministic_and_runs_in_the_mujoco_world(tmp_path, react):
    data = walk_through_robot(react)
    first, second = (standing_robot(build(tmp_path, data, KinematicWorld), 5.0)[2] for _ in range(2))
    assert first == second
    touched, _, _ = standing_robot(build(tmp_path, data, World), 9.0)
    assert touched == set()


def test_a_free_path_is_walked_on_time(tmp_path):
    free = scenes.person("walker", 0.0, 4.0, 0.0, react="social_force", path=[{"to": [6.0, 4.0], "speed": 1.2}])
    data = scenes.scenario([free], duration=3.0)
    scripted = build(tmp_path, {**data, "people": [{**free, "react": "none"}]}, KinematicWorld)
    steered = build(tmp_path, data, KinematicWorld)
    lags = [math.dist(standing_robot(scripted, t)[2][0], standing_robot(steered, t)[2][0]) for t in (1.0, 2.0, 3.0)]
    # social force relaxes toward her preferred velocity in TAU = 0.5 s: while the script speeds up
    # (at 1.5 m/s^2) she falls up to 0.38 m behind (at 1 s), then catches up
    assert max(lags) < 0.45 and lags[-1] < 0.1


def test_bad_react_value_is_a_one_line_error(tmp_path):
    data = walk_through_robot("dodge")
    path = scenes.write(tmp_path, data)
    with pytest.raises(ConfigError) as err:
        load_scenario(str(path))
    message = str(err.value)
    assert "\n" not in message and str(path) in message and "people[0].react" in message and "'dodge'" in message


def corridor_pass(react: str) -> dict:
    """A 2.0 m corridor (walls at y = +-1.0, no pillars) with the robot standing in the
    middle; walker's script passes it 0.5 m to its left, 0.32 m from the wall with her
    radius, and the robot pushes her toward it (blind to walls, social force put her 0.15
    m into the wall here)."""
    walker = scenes.person("walker", 4.0, 0.5, math.pi, react=react, path=[{"to": [-1.5, 0.5], "speed": 1.0}])
    target = scenes.person("target", 8.0, 0.0)
    arena = {"type": "corridor", "corridor": {"width": 2.0, "pillars": []}}
    return scenes.scenario([walker, target], target="target", duration=8.0, arena=arena)


@pytest.mark.parametrize("react", REACTIONS)
def test_a_person_passing_the_robot_keeps_off_the_corridor_wall(tmp_path, react):
    world = build(tmp_path, corridor_pass(react), KinematicWorld)
    radius = world.people[0].column.radius
    gap, touched = math.inf, set()
    while world.time < 8.0 - 1e-9:
        world.update_people()
        world.robot.control_step(world.time)
        world.step(10)
        touched |= world.touching()[0]
        gap = min(gap, min(o.distance(world.people_xy()[0]) for o in world.layout.obstacles))
    assert touched == set() and gap >= radius
    if react == "orca":  # social force holds her in front of the robot, between its push and the wall's
        assert math.dist(world.people_xy()[0], (-1.5, 0.5)) < 0.05  # past the robot and back on her script


def test_a_walker_squeezing_past_the_robot_in_a_corridor_does_not_swing(tmp_path):
    """Social force between the standing robot and the corridor's wall (2.5 m wide): her
    velocity turns smoothly as she passes (one Euler step per 0.25 s choice swung her from
    side to side, 2.6 m/s between choices), and she never touches the robot."""
    walker = scenes.person("walker", 6.0, 0.5, math.pi, react="social_force",
                           path=[{"to": [-1.5, 0.4], "speed": 1.1}])
    data = scenes.scenario([walker, scenes.person("target", 12.0, -0.8)], target="target", duration=12.0,
                           arena={"type": "corridor"})
    world = build(tmp_path, data, KinematicWorld)
    changes, touched, last = [], set(), None
    while world.time < 12.0 - 1e-9:
        world.update_people()
        world.robot.control_step(world.time)
        world.step(10)
        touched |= world.touching()[0]
        motion = world.crowd.motions[0]
        if last is not None and motion.position[0] > -0.8:  # passing, not yet at her goal
            changes.append(math.dist(motion.velocity, last))
        last = motion.velocity
    assert touched == set() and len(changes) > 300
    assert max(changes) < 0.6  # m/s between choices 0.25 s apart: under 2.4 m/s^2
