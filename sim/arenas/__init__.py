"""Static arenas (floor, walls, pillars, furniture, lights) built into a mujoco.MjSpec.

    layout = build_arena(spec, ArenaConfig(type="corridor"))
    layout.contains_obstacle((3.5, 0.8), margin=0.3)  # -> "arena/pillar_0"
"""
from sim.arenas.build import build_arena, set_light_scale
from sim.arenas.config import (ArenaConfig, CorridorParams, LabCorridorParams, LightChange,
                               LightingConfig, Opening, OpenParams, RoomParams)
from sim.arenas.layout import OUTSIDE, ArenaLayout, Circle, LightInfo, Rect, Region
from sim.arenas.lighting import light_scale_at

__all__ = ["build_arena", "set_light_scale", "ArenaConfig", "CorridorParams", "LabCorridorParams",
           "LightChange", "LightingConfig", "light_scale_at", "Opening", "OpenParams",
           "RoomParams", "OUTSIDE", "ArenaLayout", "Circle", "LightInfo", "Rect", "Region"]
