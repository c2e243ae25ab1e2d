"""Action repeat: the agent decides every ``k`` control steps and its action is held for ``k``.

A lever of exploration and horizon (docs/LEVERS.md): an episode of 4,000-7,000
control steps becomes one of 1,000-1,750 decisions at ``k = 4``, and each decision costs one
policy call and one sample of the update instead of ``k``. The env itself is unchanged: its
control period, physics and reward per step are the same.

Hyperparameter key ``action_repeat``: an integer in [1, 8] (1: off). In training the wrapper
:class:`ActionRepeat` steps each env ``k`` times per action (the reward is the sum of the ``k``
rewards; SB3's ``timesteps`` then count decisions, ``k`` env steps each). A model trained so
records it (``"action_repeat"`` in its ``.json``), and :class:`RepeatPolicy` holds its actions
the same way when ``evaluate``/``compare`` step the env one control step at a time.
``MODEL@N`` as a policy spec (:func:`split_decision_rate`) runs a model deciding every N control
steps instead, e.g. ``ppo_default@1`` at the control rate (its memory entries, if any, follow).
"""

from __future__ import annotations

import re
from typing import Any

import gymnasium as gym
import numpy as np

#: allowed range of ``action_repeat`` [control steps per decision]
MAX_REPEAT = 8
#: a model spec ``MODEL@N`` decides every N control steps instead of its record's repeat
_RATE = re.compile(r"^(.+)@([0-9]+)$")


def check_repeat(value: Any, name: str = "action_repeat") -> int:
    """``value`` as a repeat count, else a ``ValueError`` naming ``name`` and the range."""
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= MAX_REPEAT:
        raise ValueError(f"{name}={value!r} is out of range; allowed an integer in "
                         f"[1, {MAX_REPEAT}]")
    return value


def split_decision_rate(spec: str) -> tuple[str, int | None]:
    """``"MODEL@N"`` -> ``("MODEL", N)``; a spec without an ``@`` and digits at its end ->
    ``(spec, None)`` (so a path with an ``@`` inside it stays a path). N is not checked here:
    ``check_repeat`` does, where the spec is used."""
    match = _RATE.match(str(spec))
    return (match.group(1), int(match.group(2))) if match else (str(spec), None)


class ActionRepeat(gym.Wrapper):
    """The env, each action applied for ``repeat`` control steps (fewer if the episode ends).

    ``step`` returns the last step's observation and info, the sum of the rewards, and the end
    flags of the step that ended it; ``info["repeated_steps"]`` is how many control steps ran.
    """

    def __init__(self, env: gym.Env, repeat: int) -> None:
        super().__init__(env)
        self.repeat = check_repeat(repeat)

    def step(self, action):
        total, steps = 0.0, 0
        while True:
            obs, reward, terminated, truncated, info = self.env.step(action)
            total += float(reward)
            steps += 1
            if terminated or truncated or steps == self.repeat:
                break
        info = {**info, "repeated_steps": steps}
        return obs, total, terminated, truncated, info


class RepeatPolicy:
    """A policy trained with :class:`ActionRepeat`, acting on every control step: it asks the
    inner policy on the first step of an episode and on every ``repeat``-th step after it, and
    returns the held action between (the recurrent state, if any, is held with it)."""

    def __init__(self, inner: Any, repeat: int) -> None:
        self.inner, self.repeat = inner, check_repeat(repeat)
        self._count = 0  # control steps since the inner policy was last asked
        self._held: tuple[np.ndarray, Any] | None = None  # its last answer; None: a new episode

    def reset(self) -> None:
        """A new episode: the next call asks the inner policy."""
        self._held = None
        if hasattr(self.inner, "reset"):
            self.inner.reset()

    def predict(self, observation: np.ndarray, state: Any = None,
                episode_start: np.ndarray | None = None, deterministic: bool = True
                ) -> tuple[np.ndarray, Any]:
        """As SB3's ``predict``; a new decision every ``repeat`` calls (and at an episode's
        start), the held one otherwise."""
        start = episode_start is not None and bool(np.any(episode_start))
        if start:
            self._held = None
        if self._held is None or self._count >= self.repeat:
            self._held = self.inner.predict(observation, state=state,
                                            episode_start=episode_start,
                                            deterministic=deterministic)
            self._count = 0
        self._count += 1
        return self._held
