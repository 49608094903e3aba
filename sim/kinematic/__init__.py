"""A MuJoCo-free kinematic world for the env's ``state`` mode (and ``mpf tune --mode state``).

The robot is a unicycle driven by the Dingo's base controller logic (VelocityRamp) and
integrated exactly between control ticks; the people run the same MotionModel as in
the MuJoCo world; contacts come from 2-D footprints with height ranges. The interface
is the subset of sim.world.World that the render-free FrameClock and the env use.
"""
from sim.kinematic.world import KinematicWorld

__all__ = ["KinematicWorld"]
