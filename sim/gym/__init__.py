"""Gymnasium env of the simulator, registered as ``mpf/PersonFollowing-v0`` on import.

Gymnasium 1.x has no plugin entry points: ``import sim.gym`` first, or name the module
in the id: ``gymnasium.make("sim.gym:mpf/PersonFollowing-v0", scenario=..., obs_mode=...)``.
"""
from __future__ import annotations

import gymnasium

ENV_ID = "mpf/PersonFollowing-v0"


def register_envs() -> None:
    """Register ENV_ID (idempotent); the env class loads on first make."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(ENV_ID, entry_point="sim.gym.env:PersonFollowingEnv")


register_envs()
