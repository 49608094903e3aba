"""The simulator. Headless rendering needs an OpenGL platform chosen before mujoco is
imported: EGL (Mesa's CPU renderer on these machines) unless MUJOCO_GL says otherwise."""
import os

os.environ.setdefault("MUJOCO_GL", "egl")
