"""Gymnasium environments composed of the physics world and the coverage task.

``VortexClimbEnv`` is imported on first use, so that ``vortex_env.envs.observation`` (the
observation's index table, which the controllers in ``baselines`` read) loads without pymunk.
"""

from typing import Any

__all__ = ["VortexClimbEnv"]


def __getattr__(name: str) -> Any:
    if name == "VortexClimbEnv":
        from vortex_env.envs.climb_env import VortexClimbEnv

        return VortexClimbEnv
    raise AttributeError(f"module 'vortex_env.envs' has no attribute {name!r}")
