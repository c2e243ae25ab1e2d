"""Gymnasium environments composed of the physics world and the coverage task."""

from vortex_env.envs.climb_env import VortexClimbEnv

__all__ = ["VortexClimbEnv"]
