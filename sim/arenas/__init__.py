"""Static arenas (floor, walls, pillars, furniture, lights) built into a mujoco.MjSpec.

    layout = build_arena(spec, ArenaConfig(type="corridor"))
    layout.contains_obstacle((3.5, 0.8), margin=0.3)  # -> "arena/pillar_0"
"""
from sim.arenas.build import build_arena, set_light_scale
from sim.arenas.config import (ArenaConfig, CorridorParams, LabCorridorParams, LightingConfig,
                               Opening, OpenParams, RoomParams)
from sim.arenas.layout import OUTSIDE, ArenaLayout, Circle, LightInfo, Rect, Region

__all__ = ["build_arena", "set_light_scale", "ArenaConfig", "CorridorParams", "LabCorridorParams",
           "LightingConfig", "Opening", "OpenParams", "RoomParams", "OUTSIDE", "ArenaLayout",
           "Circle", "LightInfo", "Rect", "Region"]
