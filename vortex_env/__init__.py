"""vortex_env: a Gymnasium simulator of tethered vortex-adhesion climbing robots.

``import vortex_env`` registers ``VortexSawtooth-v0`` (default scenario
``"paper-sawtooth-ceiling"``, the paper's Fig. 7) and ``VortexPulse-v0``
(``"paper-pulse-floor"``, Fig. 8). ``SCENARIOS`` lists the presets.
"""

from gymnasium.envs.registration import register, registry

from vortex_env.scenarios import SCENARIOS, ScenarioConfig

__all__ = ["SCENARIOS", "ScenarioConfig"]
__version__ = "0.1.0"

for _id, _kind in (("VortexSawtooth-v0", "sawtooth"), ("VortexPulse-v0", "pulse")):
    if _id not in registry:
        # the env ends episodes itself at 1.5x the trajectory's duration (truncated=True)
        register(id=_id, entry_point="vortex_env.envs.climb_env:VortexClimbEnv",
                 kwargs={"path_kind": _kind}, disable_env_checker=False)
