"""Simulated people: configs, look-alikes, scripted motion, MuJoCo figures and runtime."""
from sim.humans.build import add_person
from sim.humans.config import (PALETTE, ApproachRobot, Appearance, JacketEvent,
                               PersonConfig, SpeedEvent, StartPose, Turn, Wait, WalkTo, rgb)
from sim.humans.lookalike import derive_lookalike, random_appearance
from sim.humans.motion import MotionModel, MotionState, path_points
from sim.humans.runtime import Person

__all__ = ["PALETTE", "ApproachRobot", "Appearance", "JacketEvent", "MotionModel",
           "MotionState", "Person", "PersonConfig", "SpeedEvent", "StartPose", "Turn",
           "Wait", "WalkTo", "add_person", "derive_lookalike", "path_points",
           "random_appearance", "rgb"]
