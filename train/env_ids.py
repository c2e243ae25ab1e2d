"""The registered env id of a preset or of a training mix: one function for every caller."""

from __future__ import annotations

from collections.abc import Iterable

#: the ids ``vortex_env`` registers (``gymnasium.make("vortex_env:<id>")``)
ENV_IDS = ("VortexSawtooth-v0", "VortexPulse-v0")


def env_id(scenarios: str | Iterable[str], mixed: str = "VortexSawtooth-v0") -> str:
    """The env id of the presets' shared path kind: ``VortexPulse-v0`` for pulse paths,
    ``VortexSawtooth-v0`` for sawtooth ones; ``mixed`` when they do not share one (or none is a
    known preset).

    The preset decides the path either way; the id is what ``spec.id`` and the monitor logs
    show, and which section of a hyperparameter file applies (``mixed="default"`` there).
    """
    from vortex_env.scenarios import SCENARIOS

    names = (scenarios,) if isinstance(scenarios, str) else tuple(scenarios)
    kinds = {SCENARIOS[s].path for s in names if s in SCENARIOS}
    if len(kinds) != 1:
        return mixed
    return "VortexPulse-v0" if kinds == {"pulse"} else "VortexSawtooth-v0"
