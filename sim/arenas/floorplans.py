"""The four arena floor plans: parameters -> Plan. World-frame metres, robot at the
origin facing +x."""
from __future__ import annotations

import math

import numpy as np

from sim.arenas.config import CorridorParams, LabCorridorParams, OpenParams, Opening, RoomParams
from sim.arenas.layout import Circle, Rect, Region
from sim.arenas.plan import LightPlacement, Plan, Solid, ceiling_lights, hall, wall_x, wall_y
from sim.arenas.textures import WALL_HEIGHT

TABLE_HEIGHT = 0.75
SHELF_HEIGHT = 1.9
DOOR_WIDTH = 1.0
DOOR_LEAF_OPEN = 1.75
"""Opening angle of the room's door leaf from the closed position (rad)."""


def plan_open(p: OpenParams) -> Plan:
    """A square paved floor centred on the origin inside low boundary walls; sunlight."""
    h = p.size / 2
    solids = (wall_x("arena/boundary_south", -h, -h, h, -1, p.wall_height, "wall_low")
              + wall_x("arena/boundary_north", h, -h, h, +1, p.wall_height, "wall_low")
              + wall_y("arena/boundary_west", -h, -h, h, -1, p.wall_height, "wall_low")
              + wall_y("arena/boundary_east", h, -h, h, +1, p.wall_height, "wall_low"))
    sun_dir = tuple(np.array([0.4, 0.25, -1.0]) / np.linalg.norm([0.4, 0.25, -1.0]))
    sun = LightPlacement("arena/light_sun", (0.0, 0.0, 10.0), directional=True, dir=sun_dir)
    return Plan("open", tuple(solids), (Region(-h, -h, h, h),), "floor_paving", None, (sun,))


def plan_corridor(p: CorridorParams) -> Plan:
    """A corridor x in [-start_behind, length - start_behind], |y| <= width / 2."""
    x0, x1 = -p.start_behind, p.length - p.start_behind
    solids, regions = hall("arena/corridor", x0, x1, p.width / 2, p.openings, WALL_HEIGHT,
                           "wall_corridor")
    solids += [Solid(Circle(f"arena/pillar_{i}", x, y, p.pillar_radius, WALL_HEIGHT), "pillar")
               for i, (x, y) in enumerate(p.pillars)]
    lights = ceiling_lights([(x, 0.0) for x in _even(x0, x1, min(6, max(2, round(p.length / 4))))],
                            WALL_HEIGHT)
    return Plan("corridor", tuple(solids), tuple(regions), "floor_tiles", WALL_HEIGHT, lights)


def plan_room(p: RoomParams) -> Plan:
    """A room x in [-start_behind, length - start_behind], |y| <= width / 2 with a door in
    the left wall near the far end (leading into a short passage) and furniture."""
    x0, x1, hw = -p.start_behind, p.length - p.start_behind, p.width / 2
    door = Opening(x1 - 1.5, "left", DOOR_WIDTH, 1.6)
    solids, regions = hall("arena/room", x0, x1, hw, (door,), WALL_HEIGHT, "wall_room")
    if p.furniture:
        solids += _room_furniture(x0, x1, hw, hinge=(door.x + DOOR_WIDTH / 2, hw))
    lights = ceiling_lights([(x0 + f * p.length, s * hw / 2) for f in (0.25, 0.75) for s in (1, -1)],
                            WALL_HEIGHT)
    return Plan("room", tuple(solids), tuple(regions), "floor_wood", WALL_HEIGHT, lights)


def _room_furniture(x0: float, x1: float, hw: float, hinge: tuple[float, float]) -> list[Solid]:
    """Tables, shelves, a free-standing bookcase, a sofa against the far wall and the open
    door leaf, placed relative to the walls."""
    def box(name, cx, cy, hx, hy, height, material, yaw=0.0):
        return Solid(Rect(f"arena/{name}", cx, cy, hx, hy, yaw, height), material)

    leaf_dir = -math.pi / 2 + (DOOR_LEAF_OPEN - math.pi / 2)  # swung into the room
    leaf_half = DOOR_WIDTH / 2 - 0.05
    return [
        box("table_0", x0 + 3.5, -hw + 1.3, 0.8, 0.45, TABLE_HEIGHT, "wood_light"),
        box("table_1", x1 - 2.0, -hw + 1.6, 0.45, 0.7, TABLE_HEIGHT, "wood_light"),
        box("shelf_0", x0 + 3.0, -hw + 0.2, 1.0, 0.2, SHELF_HEIGHT, "wood_dark"),
        box("shelf_1", x0 + 0.2, hw - 1.2, 0.2, 0.9, SHELF_HEIGHT, "wood_dark"),
        box("bookcase", x0 + 5.0, hw - 1.8, 0.2, 0.6, SHELF_HEIGHT, "wood_dark"),
        box("sofa_seat", x1 - 0.55, -0.3, 0.35, 1.0, 0.45, "fabric"),
        box("sofa_back", x1 - 0.1, -0.3, 0.1, 1.0, 0.85, "fabric"),
        box("door_leaf", hinge[0] + leaf_half * math.cos(leaf_dir), hinge[1] + leaf_half * math.sin(leaf_dir),
            leaf_half, 0.025, 2.0, "door", yaw=leaf_dir),
    ]


def plan_lab_corridor(p: LabCorridorParams) -> Plan:
    """A corridor with an open lab area (desks, a cabinet) on its left over `lab_x` and a
    cross junction at `junction_x`."""
    x0, x1, hw = -p.start_behind, p.length - p.start_behind, p.width / 2
    lo, hi = p.lab_x
    openings = (Opening((lo + hi) / 2, "left", hi - lo, p.lab_depth),
                Opening(p.junction_x, "left", p.junction_width, p.junction_depth),
                Opening(p.junction_x, "right", p.junction_width, p.junction_depth))
    solids, regions = hall("arena/lab_corridor", x0, x1, hw, openings, WALL_HEIGHT, "wall_lab")
    rows = [hw + 1.4] + ([hw + p.lab_depth - 0.6] if p.lab_depth >= 3.6 else [])
    columns = _even(lo + 0.2, hi - 0.8, max(1, int((hi - lo - 1.0) // 1.9)))
    solids += [Solid(Rect(f"arena/desk_{r}_{c}", x, y, 0.7, 0.35, 0.0, TABLE_HEIGHT), "wood_light")
               for r, y in enumerate(rows) for c, x in enumerate(columns)]
    solids.append(Solid(Rect("arena/cabinet", hi - 0.25, hw + p.lab_depth / 2, 0.25, 0.6, 0.0,
                             SHELF_HEIGHT), "wood_dark"))
    points = [(x, 0.0) for x in _even(x0, x1, 4)] + [(x, hw + p.lab_depth / 2) for x in _even(lo, hi, 2)]
    return Plan("lab_corridor", tuple(solids), tuple(regions), "floor_lino", WALL_HEIGHT,
                ceiling_lights(points, WALL_HEIGHT))


def _even(lo: float, hi: float, n: int) -> list[float]:
    """Centres of n equal cells dividing [lo, hi]."""
    step = (hi - lo) / n
    return [lo + step * (i + 0.5) for i in range(n)]


PLANNERS = {"open": plan_open, "corridor": plan_corridor, "room": plan_room,
            "lab_corridor": plan_lab_corridor}
"""Arena type -> plan function taking that type's parameter block."""
