"""PPO / SAC / residual-on-PID construction from plain hyperparameters, and the training envs
(TQC, CrossQ and recurrent PPO: ``train.extra_algos``; the hyperparameter files and their
checks: ``train.recipes``).

The training envs draw a scenario from the mix at every reset (``ScenarioMix``), and with
``rsi_prob`` start that fraction of episodes part-way along the path (reference-state
initialisation); the residual algorithm wraps each env so that its action is the PID's plus a
bounded learned correction (``ResidualWrapper``, whose PID part is ``baselines.PIDPolicy``
itself); the memory levers add entries to the observation (``train.memory``).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from baselines import PIDPolicy
from train.action_repeat import ActionRepeat
from train.env_ids import env_id
from train.extra_algos import (  # noqa: F401  (OFF_POLICY, model_class: train.training's)
    CONTRIB_ALGOS,
    OFF_POLICY,
    algo_kwargs,
    build_contrib_model,
    model_class,
)
from train.memory import MemoryObservation, MemorySpec
from train.policies import RESIDUAL_SCALE, ResidualComposer
from train.recipes import PPO_KEYS, SAC_KEYS
from vortex_env.envs.start import MAX_YAW_JITTER, START_KINDS
from vortex_env.scenarios import ScenarioConfig, resolve_scenario

#: the gymnasium.make kwargs that are scenario fields (the rest: physics, reward, render_mode ...)
SCENARIO_FIELDS = frozenset(ScenarioConfig.__dataclass_fields__)

#: the default training mix: both paper scenarios and the wall presets
DEFAULT_MIX = ("paper-sawtooth-ceiling", "paper-pulse-floor", "wall-sawtooth", "wall-pulse")


def vec_env_class(hp: dict[str, Any]):
    """The vector-env class that ``hp["vec_env"]`` names (default ``dummy``;
    ``train.recipes.VEC_ENVS``)."""
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    from train.vec_envs import GroupedSubprocVecEnv

    return {"subproc": SubprocVecEnv, "grouped": GroupedSubprocVecEnv}.get(
        hp.get("vec_env", "dummy"), DummyVecEnv)


class ScenarioMix(gym.Wrapper):
    """At each reset, switch the env to a scenario of ``scenarios``: drawn with a seeded
    generator, or in turn with ``cycle=True`` (evaluation: each scenario once per round).

    ``area_scale=(lo, hi)`` also draws the scan lines' length as a uniform fraction of the
    preset's (training only): short lines put a corner or a return every few seconds, where the
    full-size areas give one per 10-35 s and an episode that fails there never sees the next.

    ``overrides``: ``ScenarioConfig`` fields (e.g. ``adhesion="agent"``, ``noise=False``) kept
    over every preset drawn, passed with each reset's options (the env keeps its own
    ``gymnasium.make`` keywords over a new preset as well; passing them makes the mix
    independent of how the env was made).

    ``episode_seed``: every reset seeds the env with it (evaluation: each round replays the
    same episodes, one per scenario with ``cycle=True``, so that the points of a learning
    curve, and the PID's level drawn beside them, are the same episodes).

    ``start_prob``: the fraction of resets that start part-way along the path, at a point drawn
    as ``start_kind`` says (``"random"``, ``"segment"``, ``"corner"``: the env's ``start``
    reset option, ``vortex_env.envs.start``); the draw uses the mix's generator.
    ``start_yaw_jitter``: the half-width [rad] of those starts' heading offset (the env's
    ``start_yaw_jitter`` option; None: its default, 0.05 rad): a wide one starts the robot
    part-way into a turn, e.g. leaning off the vertical at the top of a climb.
    ``start_lag``: the largest distance [m] those starts put the robot behind p_ref (the env's
    ``start_lag`` option; None: its default, 0): a robot that arrives late, as one does after
    sliding at a corner.
    """

    def __init__(self, env: gym.Env, scenarios: tuple[str, ...], cycle: bool = False,
                 area_scale: tuple[float, float] | None = None,
                 overrides: dict[str, Any] | None = None,
                 episode_seed: int | None = None, start_prob: float = 0.0,
                 start_kind: str = "random", start_yaw_jitter: float | None = None,
                 start_lag: float | None = None) -> None:
        super().__init__(env)
        if not scenarios:
            raise ValueError("scenarios must name at least one preset")
        if not 0.0 <= start_prob <= 1.0:
            raise ValueError(f"rsi_prob={start_prob!r} is out of range; allowed [0, 1]")
        if start_kind not in START_KINDS[1:]:
            raise ValueError(f"rsi_start={start_kind!r}; allowed one of {list(START_KINDS[1:])}")
        self.start_prob, self.start_kind = float(start_prob), start_kind
        self.start_yaw_jitter = start_yaw_jitter  # checked by the env at each drawn start
        self.start_lag = start_lag  # likewise
        if area_scale is not None:
            if not isinstance(area_scale, (list, tuple)) or len(area_scale) != 2:
                raise ValueError(f"area_scale={area_scale!r} must be a pair [lo, hi]; "
                                 "allowed 0 < lo <= hi <= 1")
            lo, hi = (float(v) for v in area_scale)
            if not 0.0 < lo <= hi <= 1.0:
                raise ValueError(f"area_scale={list(area_scale)!r} is out of range; "
                                 "allowed 0 < lo <= hi <= 1")
            area_scale = (lo, hi)
        self.scenarios = tuple(scenarios)
        self.overrides = dict(overrides or {})
        #: each preset's scan-line length [m] (with the overrides), which area_scale scales
        self._full_length = {n: resolve_scenario(n, self.overrides).area_length
                             for n in self.scenarios}
        self.cycle = cycle
        self.area_scale = area_scale
        self.episode_seed = episode_seed
        self._rng = np.random.default_rng(0)
        self._count = 0
        self.current: str | None = None  # the preset of the current episode

    def reset(self, *, seed: int | None = None, options: dict | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset into the next scenario (see the class docstring)."""
        if self.episode_seed is not None:
            seed = self.episode_seed
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        if self.cycle:
            name = self.scenarios[self._count % len(self.scenarios)]
        else:
            name = self.scenarios[int(self._rng.integers(len(self.scenarios)))]
        self._count += 1
        self.current = name
        options = {**self.overrides, **(options or {}), "scenario": name}
        if self.area_scale is not None:
            options["area_length"] = (self._full_length[name]
                                      * float(self._rng.uniform(*self.area_scale)))
        if self.start_prob > 0.0 and float(self._rng.uniform()) < self.start_prob:
            options["start"] = self.start_kind
            if self.start_yaw_jitter is not None:
                options["start_yaw_jitter"] = self.start_yaw_jitter
            if self.start_lag is not None:
                options["start_lag"] = self.start_lag
        return self.env.reset(seed=seed, options=options)

    def set_start_yaw_jitter(self, value: float) -> None:
        """Set the drawn starts' heading jitter [rad] from the next reset on (a lean curriculum:
        ``train.callbacks.YawJitterSchedule`` calls it through the vector env's
        ``env_method``); a ``ValueError`` outside [0, ``MAX_YAW_JITTER``]."""
        if isinstance(value, bool) or not 0.0 <= float(value) <= MAX_YAW_JITTER:
            raise ValueError(f"start_yaw_jitter={value!r} is out of range; allowed "
                             f"[0, {MAX_YAW_JITTER:g}] rad")
        self.start_yaw_jitter = float(value)


class SuccessInfo(gym.Wrapper):
    """Adds ``info["is_success"]`` at an episode's end: whether it ended ``completed`` (the
    key SB3's ``EvalCallback`` reads: the periodic evaluation then logs ``eval/success_rate``
    and ``evaluations.npz`` has ``successes``, one flag per episode)."""

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        if terminated or truncated:
            info = {**info, "is_success": info.get("termination_reason") == "completed"}
        return obs, reward, terminated, truncated, info


class ResidualWrapper(gym.Wrapper):
    """The agent's action is a correction in [-1, 1] added (times ``scale``) to the PID's."""

    def __init__(self, env: gym.Env, scale: float = RESIDUAL_SCALE) -> None:
        super().__init__(env)
        self.composer = ResidualComposer(PIDPolicy(env), scale)
        self._obs: np.ndarray | None = None
        self._start = True

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._obs, self._start = obs, True
        self.composer.pid.reset()
        return obs, info

    def step(self, action):
        start = np.array([self._start])
        self._start = False
        full = self.composer.compose(self._obs, np.asarray(action, dtype=np.float32), start)
        obs, reward, terminated, truncated, info = self.env.step(full)
        self._obs = obs
        return obs, reward, terminated, truncated, info


def make_env_fn(scenarios: tuple[str, ...], *, residual: bool = False,
                residual_scale: float | None = None, env_kwargs: dict | None = None,
                cycle: bool = False, area_scale: tuple[float, float] | None = None,
                episode_seed: int | None = None, memory: MemorySpec | None = None,
                start: tuple[float, str, float | None, float | None] | None = None,
                repeat: int = 1):
    """A picklable env factory for SB3's ``make_vec_env``. The env's id is the one the mix's
    presets share (``train.env_ids.env_id``; ``VortexSawtooth-v0`` for a mixed one).
    ``memory``: the observation's memory entries (``train.memory``); ``start``:
    ``(rsi_prob, rsi_start, rsi_yaw_jitter, rsi_lag)``; ``repeat``: control steps per decision
    (``train.action_repeat``)."""
    if residual and residual_scale is None:
        raise ValueError("make_env_fn(residual=True) needs residual_scale")
    mix_id = env_id(scenarios)

    def _make() -> gym.Env:
        import vortex_env  # noqa: F401  (registers the ids in subprocesses)

        env = gym.make(f"vortex_env:{mix_id}", scenario=scenarios[0], **(env_kwargs or {}))
        overrides = {k: v for k, v in (env_kwargs or {}).items() if k in SCENARIO_FIELDS}
        env = ScenarioMix(SuccessInfo(env), scenarios, cycle, area_scale, overrides,
                          episode_seed, *(start or (0.0, "random")))
        if residual:
            env = ResidualWrapper(env, residual_scale)
        if repeat > 1:
            env = ActionRepeat(env, repeat)
        if memory is not None and memory.active:
            env = MemoryObservation(env, memory)
        return env

    return _make


def build_model(algo: str, venv: Any, hp: dict[str, Any], seed: int,
                tensorboard_log: str | None = None):
    """The SB3 model for ``algo`` on ``venv`` with hyperparameters ``hp``."""
    from stable_baselines3 import PPO, SAC

    if algo in CONTRIB_ALGOS:
        return build_contrib_model(algo, venv, hp, seed, tensorboard_log)

    policy_kwargs: dict[str, Any] = {"net_arch": list(hp.get("net_arch", [64, 64]))}
    if "log_std_init" in hp:
        policy_kwargs["log_std_init"] = float(hp["log_std_init"])
    if algo == "sac":
        kwargs = algo_kwargs(SAC_KEYS, hp)
        policy_kwargs.pop("log_std_init", None)
        return SAC(hp.get("policy", "MlpPolicy"), venv, seed=seed, device="cpu", verbose=0,
                   policy_kwargs=policy_kwargs, tensorboard_log=tensorboard_log, **kwargs)
    kwargs = algo_kwargs(PPO_KEYS, hp)
    policy: Any = hp.get("policy", "MlpPolicy")
    if hp.get("symmetric_policy"):  # the MLP actor-critic, mirror-symmetric (train.symmetry)
        from train.symmetry import SymmetricPolicy, symmetric_policy_kwargs

        policy = SymmetricPolicy
        policy_kwargs.update(symmetric_policy_kwargs(MemorySpec.from_mapping(hp),
                                                     int(venv.action_space.shape[0])))
    return PPO(policy, venv, seed=seed, device="cpu", verbose=0,
               policy_kwargs=policy_kwargs, tensorboard_log=tensorboard_log, **kwargs)
