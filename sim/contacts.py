"""Contacts between the robot and people, and who was at fault (nuPlan's at-fault rule,
adapted to a robot among pedestrians).

At each contact onset (the robot starts touching a person it did not touch at the
previous 50 Hz control tick) the robot is at fault when

- its base_link velocity toward her exceeds FAULT_SPEED: the world velocity at the
  previous tick (the approach speed; by the onset tick MuJoCo's contact has already
  stopped a robot driving into an immovable mocap person) projected on the unit vector
  from base_link to her axis at the onset, or
- a command in force at a control tick within the last COMMAND_WINDOW seconds (onset
  included) drove it toward her: forward speed times the heading at that tick, projected
  on the same unit vector, above zero.

So a robot driving into a standing person is at fault, and so is one commanded toward
her that is still slow (ramping up); a person walking into a standing robot, or into one
backing away from her, is not.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import asdict, dataclass

FAULT_SPEED = 0.1
"""Robot speed toward the person (m/s) above which a contact is the robot's fault."""
COMMAND_WINDOW = 0.2
"""How far back (s) a command toward the person makes a contact the robot's fault."""


@dataclass(frozen=True)
class Contact:
    """One contact onset: time (s), who, speeds along base_link -> person (m/s)."""

    t: float
    person: str
    robot_toward_mps: float
    """Robot's speed toward her (m/s; negative: moving away)."""
    person_toward_mps: float
    """Her speed toward the robot (m/s; negative: moving away)."""
    commanded_toward: bool
    """Whether a command of the last COMMAND_WINDOW s drove the robot toward her."""
    at_fault: bool


def speed_toward(velocity, origin, point) -> float:
    """Component (m/s) of the (2,) ``velocity`` along the unit vector from ``origin`` to
    ``point`` ((2,) m each); 0 when they coincide."""
    dx, dy = point[0] - origin[0], point[1] - origin[1]
    norm = math.hypot(dx, dy)
    return 0.0 if norm == 0.0 else float((velocity[0] * dx + velocity[1] * dy) / norm)


def robot_at_fault(robot_toward: float, commanded_toward: bool) -> bool:
    """The at-fault rule of one contact onset (module docstring)."""
    return robot_toward > FAULT_SPEED or commanded_toward


class ContactLog:
    """Contact onsets with people over an episode, each judged by the at-fault rule.

    ``names``: the people's names, in the world's order.
    """

    def __init__(self, names):
        self.names = tuple(names)
        self.contacts: list[Contact] = []
        self._touching: set[int] = set()
        self._velocity = (0.0, 0.0)  # robot's world velocity at the last tick (m/s)
        self._commands: deque[tuple[float, float, float]] = deque()  # (t s, commanded world velocity m/s)

    def on_tick(self, t: float, robot_pose, robot_v: float, command_v: float, people_xy,
                people_v, touching: set[int]) -> None:
        """Control-tick update at time ``t`` (s): ``robot_pose`` (world, m, rad) with forward
        speed ``robot_v`` (m/s) under the forward command ``command_v`` (m/s); (P, 2)
        ``people_xy`` (m) and ``people_v`` (m/s) in the world; ``touching``: indices of
        the people in contact now."""
        c, s = math.cos(robot_pose.yaw), math.sin(robot_pose.yaw)
        approach, self._velocity = self._velocity, (robot_v * c, robot_v * s)
        self._commands.append((t, command_v * c, command_v * s))
        while self._commands[0][0] < t - COMMAND_WINDOW - 1e-9:
            self._commands.popleft()
        robot_xy = (robot_pose.x, robot_pose.y)
        for index in sorted(touching - self._touching):
            person_xy = people_xy[index]
            toward = speed_toward(approach, robot_xy, person_xy)
            commanded = any(speed_toward((vx, vy), robot_xy, person_xy) > 0.0 for _, vx, vy in self._commands)
            self.contacts.append(Contact(round(t, 4), self.names[index], round(toward, 4),
                                         round(speed_toward(people_v[index], person_xy, robot_xy), 4),
                                         commanded, bool(robot_at_fault(toward, commanded))))
        self._touching = set(touching)

    def summary(self) -> dict:
        """metrics.json's contact keys: ``collisions`` (onsets), ``at_fault_collisions``,
        ``collisions_by_person`` (name -> onsets, only those touched) and ``contacts``
        (every onset with its evidence)."""
        by_person: dict[str, int] = {}
        for contact in self.contacts:
            by_person[contact.person] = by_person.get(contact.person, 0) + 1
        return {"collisions": len(self.contacts),
                "at_fault_collisions": sum(c.at_fault for c in self.contacts),
                "collisions_by_person": by_person,
                "contacts": [asdict(c) for c in self.contacts]}

