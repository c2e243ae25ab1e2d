"""The ``pid+pursuit`` named policy: ``baselines.PIDPursuitPolicy``, the PID on scan lines and
pursuit's in-place turns at the corners (docs/TRAINING.md has its results)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from baselines import PIDPursuitPolicy

#: the experiments' named policies: name -> factory(env) -> policy
EXPERIMENT_POLICIES: dict[str, Callable[[Any], Any]] = {
    "pid+pursuit": lambda env: PIDPursuitPolicy(env),
}
