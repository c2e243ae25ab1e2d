"""PPO / SAC / residual-on-PID construction from plain hyperparameters, and the training envs
(TQC, CrossQ and recurrent PPO: ``train.extra_algos``).

The training envs draw a scenario from the mix at every reset (``ScenarioMix``), and with
``rsi_prob`` start that fraction of episodes part-way along the path (reference-state
initialisation); the residual algorithm wraps each env so that its action is the PID's plus a
bounded learned correction (``ResidualWrapper``, whose PID part is ``baselines.PIDPolicy``
itself); the memory levers add entries to the observation (``train.memory``).
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import yaml

from baselines import PIDPolicy
from train.action_repeat import MAX_REPEAT, ActionRepeat
from train.env_ids import ENV_IDS, env_id
from train.extra_algos import (  # noqa: F401  (OFF_POLICY, model_class: train.training's)
    ALGO_KEYS,
    CONTRIB_ALGOS,
    OFF_POLICY,
    POLICY_KEYS,
    build_contrib_model,
    check_algo_hyperparams,
    check_extra_hyperparam,
    model_class,
)
from train.memory import MEMORY_KEYS, MemoryObservation, MemorySpec
from train.policies import RESIDUAL_SCALE, ResidualComposer
from vortex_env.envs.start import START_KINDS
from vortex_env.scenarios import ScenarioConfig, resolve_scenario

#: the gymnasium.make kwargs that are scenario fields (the rest: physics, reward, render_mode ...)
SCENARIO_FIELDS = frozenset(ScenarioConfig.__dataclass_fields__)

ALGOS = ("ppo", "sac", "residual", *CONTRIB_ALGOS)
#: the default training mix: both paper scenarios and the wall presets
DEFAULT_MIX = ("paper-sawtooth-ceiling", "paper-pulse-floor", "wall-sawtooth", "wall-pulse")
HYPERPARAMS_DIR = Path(__file__).resolve().parent / "hyperparams"
#: PPO deciding on every control step (ppo.yaml without its action repeat): imitate's default
EVERY_STEP_HYPERPARAMS = HYPERPARAMS_DIR / "ppo_every_step.yaml"
#: keys of the YAML files that are not arguments of the SB3 algorithm
NON_ALGO_KEYS = ("n_envs", "vec_env", "train_env", "area_scale", "policy", "net_arch",
                 "log_std_init", "normalize_reward", "residual_scale", "critic_warmup_steps",
                 "freeze_obs_normalization", "rsi_prob", "rsi_start", "action_repeat",
                 *MEMORY_KEYS)
#: ``vec_env`` values: SB3's DummyVecEnv (envs stepped in turn, in this process) or SubprocVecEnv
VEC_ENVS = ("dummy", "subproc")
PPO_KEYS = ("learning_rate", "n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda",
            "clip_range", "ent_coef", "vf_coef", "max_grad_norm", "use_sde", "sde_sample_freq")
SAC_KEYS = ("learning_rate", "buffer_size", "learning_starts", "batch_size", "tau", "gamma",
            "train_freq", "gradient_steps")

#: keys whose value is an integer >= 1, and keys whose value is a number
INT_KEYS = ("n_envs", "n_steps", "batch_size", "n_epochs", "buffer_size", "train_freq",
            "gradient_steps", "critic_warmup_steps", "frame_stack", "action_repeat")
NUMBER_KEYS = ("learning_rate", "gamma", "gae_lambda", "clip_range", "ent_coef", "vf_coef",
               "max_grad_norm", "log_std_init", "residual_scale", "tau", "learning_starts",
               "rsi_prob", "memory_ct_integral_s")


#: allowed ranges (lo, hi, lo excluded?) of the keys SB3 would take without complaint, or
#: reject with an error that names neither the key nor the file
RANGES: dict[str, tuple[float, float, bool]] = {
    "learning_rate": (0.0, 1.0, True), "gamma": (0.0, 1.0, True), "gae_lambda": (0.0, 1.0, False),
    "clip_range": (0.0, 1.0, True), "ent_coef": (0.0, 1.0, False), "vf_coef": (0.0, 10.0, False),
    "max_grad_norm": (0.0, 1e3, True), "log_std_init": (-20.0, 2.0, False),
    "tau": (0.0, 1.0, True), "residual_scale": (0.0, 1.0, True), "n_steps": (2, 1e7, False),
    "n_envs": (1, 256, False), "batch_size": (1, 1e7, False), "n_epochs": (1, 1e4, False),
    "learning_starts": (0, 1e9, False), "critic_warmup_steps": (1, 1e9, False),
    "rsi_prob": (0.0, 1.0, False), "memory_prev_actions": (0, 8, False),
    "memory_ct_integral_s": (0.0, 60.0, False), "frame_stack": (1, 8, False),
    "action_repeat": (1, MAX_REPEAT, False),
}


class _PlainLoader(yaml.SafeLoader):
    """``yaml.safe_load``'s loader, reading ``1e-3`` as a number (YAML 1.1 wants ``1.0e-3``)."""


_PlainLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"))


def check_hyperparam(where: str, key: str, value: Any) -> None:
    """A hyperparameter's type and range (a YAML file's or a sweep grid's); ``where`` names it."""

    def number(v: Any) -> bool:
        return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)

    if key in INT_KEYS and not (isinstance(value, int) and not isinstance(value, bool)
                                and value >= 1):
        raise ValueError(f"{where}: {key}={value!r} must be an integer >= 1")
    if key in NUMBER_KEYS and not number(value):
        raise ValueError(f"{where}: {key}={value!r} must be a plain, finite number")
    if key == "memory_prev_actions" and (isinstance(value, bool) or not isinstance(value, int)):
        raise ValueError(f"{where}: memory_prev_actions={value!r} must be an integer in [0, 8]")
    if key in RANGES:
        lo, hi, lo_open = RANGES[key]
        if not ((lo < value if lo_open else lo <= value) and value <= hi):
            raise ValueError(f"{where}: {key}={value!r} is out of range; allowed "
                             f"{'(' if lo_open else '['}{lo:g}, {hi:g}]")
    if key == "net_arch" and not (isinstance(value, list) and value and all(
            isinstance(v, int) and not isinstance(v, bool) and v >= 1 for v in value)):
        raise ValueError(f"{where}: net_arch={value!r} must be a list of layer widths >= 1")
    if key == "area_scale" and value is not None and not (
            isinstance(value, list) and len(value) == 2 and all(number(v) for v in value)):
        raise ValueError(f"{where}: area_scale={value!r} must be a pair [lo, hi] of numbers")
    if key in ("normalize_reward", "freeze_obs_normalization", "use_sde") and not isinstance(
            value, bool):
        raise ValueError(f"{where}: {key}={value!r} must be true or false")
    if key == "train_env" and not isinstance(value, dict):
        raise ValueError(f"{where}: train_env must be a mapping of gymnasium.make kwargs")
    if key in ("policy", "vec_env") and not isinstance(value, str):
        raise ValueError(f"{where}: {key}={value!r} must be a name")
    if key == "sde_sample_freq" and not (isinstance(value, int) and not isinstance(value, bool)
                                         and value >= -1):
        raise ValueError(f"{where}: sde_sample_freq={value!r} must be an integer >= -1 (-1: "
                         "a new noise matrix only at each rollout's start)")
    if key == "rsi_start" and value not in START_KINDS[1:]:
        raise ValueError(f"{where}: rsi_start={value!r}; allowed one of {list(START_KINDS[1:])}")
    check_extra_hyperparam(where, key, value)


def read_hyperparams_file(path: Path, _chain: tuple[Path, ...] = ()) -> dict[str, Any]:
    """The sections of a hyperparameter file (``default``, env ids -> mappings), with those of
    its ``base`` file under them.

    ``base: ppo.yaml`` (a path relative to the file's folder) makes the file the base's
    sections with the file's keys over them: a key the file sets replaces the base's, except
    that mappings (``train_env``) merge key by key; the base may have a base in turn. A
    ``ValueError`` names the file for a missing base, a cycle of bases, or a file that is not
    plain YAML values.
    """
    from vortex_env.config import unknown_key_error

    where = path.resolve()
    if where in _chain:
        loop = " -> ".join(p.name for p in (*_chain[_chain.index(where):], where))
        raise ValueError(f"{_chain[-1]}: the base files form a cycle ({loop})")
    try:
        data = yaml.load(path.read_text(), Loader=_PlainLoader) or {}  # noqa: S506 (safe loader)
    except yaml.YAMLError as exc:  # a !!python tag, bad syntax: not plain values
        raise ValueError(f"{path}: not plain YAML values: {exc}") from exc
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a mapping of env id -> hyperparameters")
    base = data.pop("base", None)
    for name, section in data.items():
        if name not in ("default", *ENV_IDS):
            raise unknown_key_error(f"section of {path}", str(name),
                                    ["base", "default", *ENV_IDS])
        if section is not None and not isinstance(section, dict):
            raise ValueError(f"{path}: section {name!r} must be a mapping of hyperparameters")
    data = {name: section or {} for name, section in data.items()}
    if base is None:
        return data
    if not isinstance(base, str) or not base:
        raise ValueError(f"{path}: base={base!r} must be a file name, e.g. base: ppo.yaml")
    base_path = path.parent / base
    if not base_path.is_file():
        raise ValueError(f"{path}: base {base!r}: no such file ({base_path})")
    return _merged(read_hyperparams_file(base_path, (*_chain, where)), data)


def _merged(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``over``'s keys over it; mappings on both sides merge key by key."""
    out = dict(base)
    for key, value in over.items():
        below = out.get(key)
        out[key] = (_merged(below, value) if isinstance(below, dict) and isinstance(value, dict)
                    else value)
    return out


def load_hyperparams(algo: str, section: str = "default", path: str | Path | None = None
                     ) -> dict[str, Any]:
    """Hyperparameters of ``algo`` for the env id ``section``: the file's ``default`` section
    with the ``section`` one (``VortexSawtooth-v0`` / ``VortexPulse-v0``) over it; plain YAML
    values, each checked for its type, so that a bad file is a ``ValueError`` naming the key.
    The file may name a ``base`` file it inherits from (:func:`read_hyperparams_file`)."""
    if algo not in ALGOS:
        raise ValueError(f"--algo {algo!r} is not one of {list(ALGOS)}")
    path = Path(path) if path else HYPERPARAMS_DIR / f"{algo}.yaml"
    if not path.is_file():
        raise ValueError(f"--hyperparams {str(path)!r}: no such file")
    data = read_hyperparams_file(path)
    from vortex_env.config import unknown_key_error

    hp = dict(data.get("default", {}) or {})
    hp.update(data.get(section, {}) or {})
    allowed = set(NON_ALGO_KEYS) | set(
        SAC_KEYS if algo == "sac" else ALGO_KEYS.get(algo, PPO_KEYS)) | set(
        POLICY_KEYS.get(algo, ()))
    for key, value in hp.items():
        if key not in allowed:
            raise unknown_key_error(f"{algo} hyperparameter in {path}", key, sorted(allowed))
        if isinstance(value, str) and key not in ("policy", "vec_env", "rsi_start"):
            raise ValueError(f"{path}: {key}={value!r} must be a plain number, not a string")
        check_hyperparam(str(path), key, value)
    if algo not in ("ppo", "residual") and "critic_warmup_steps" in hp:
        raise ValueError(f"{path}: critic_warmup_steps is for ppo and residual (on-policy "
                         f"actor-critic with an MLP), not {algo}")
    if algo == "residual" and action_repeat(hp) != 1:
        raise ValueError(f"{path}: action_repeat is not for residual (its PID acts on every "
                         "control step)")
    if algo == "residual" and MemorySpec.from_mapping(hp).active:
        raise ValueError(f"{path}: the memory keys ({', '.join(MEMORY_KEYS)}) are not for "
                         "residual (its PID acts on the env's own observation)")
    check_algo_hyperparams(str(path), algo, hp)
    if hp.get("vec_env", "dummy") not in VEC_ENVS:
        raise ValueError(f"{path}: vec_env={hp['vec_env']!r} must be one of {list(VEC_ENVS)}")
    return hp


def hyperparams_section(scenarios: tuple[str, ...]) -> str:
    """The section of a hyperparameter file that applies to a mix: the env id its presets share
    (``train.env_ids.env_id``), else ``default``."""
    return env_id(scenarios, mixed="default")


def start_mix(hp: dict[str, Any]) -> tuple[float, str] | None:
    """``(rsi_prob, rsi_start)`` of the hyperparameters, None without ``rsi_prob``."""
    if not hp.get("rsi_prob"):
        return None
    return float(hp["rsi_prob"]), str(hp.get("rsi_start", "random"))


def action_repeat(hp: dict[str, Any]) -> int:
    """Control steps per decision (``train.action_repeat``; 1: off)."""
    return int(hp.get("action_repeat", 1))


def memory_spec(hp: dict[str, Any]) -> MemorySpec:
    """The memory entries the hyperparameters ask for (``train.memory``)."""
    return MemorySpec.from_mapping(hp)


def vec_env_class(hp: dict[str, Any]):
    """The SB3 vector-env class that ``hp["vec_env"]`` names (default ``dummy``)."""
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    return SubprocVecEnv if hp.get("vec_env", "dummy") == "subproc" else DummyVecEnv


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
    """

    def __init__(self, env: gym.Env, scenarios: tuple[str, ...], cycle: bool = False,
                 area_scale: tuple[float, float] | None = None,
                 overrides: dict[str, Any] | None = None,
                 episode_seed: int | None = None, start_prob: float = 0.0,
                 start_kind: str = "random") -> None:
        super().__init__(env)
        if not scenarios:
            raise ValueError("scenarios must name at least one preset")
        if not 0.0 <= start_prob <= 1.0:
            raise ValueError(f"rsi_prob={start_prob!r} is out of range; allowed [0, 1]")
        if start_kind not in START_KINDS[1:]:
            raise ValueError(f"rsi_start={start_kind!r}; allowed one of {list(START_KINDS[1:])}")
        self.start_prob, self.start_kind = float(start_prob), start_kind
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
        return self.env.reset(seed=seed, options=options)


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
                start: tuple[float, str] | None = None, repeat: int = 1):
    """A picklable env factory for SB3's ``make_vec_env``. The env's id is the one the mix's
    presets share (``train.env_ids.env_id``; ``VortexSawtooth-v0`` for a mixed one).
    ``memory``: the observation's memory entries (``train.memory``); ``start``:
    ``(rsi_prob, rsi_start)``; ``repeat``: control steps per decision (``train.action_repeat``)."""
    if residual and residual_scale is None:
        raise ValueError("make_env_fn(residual=True) needs residual_scale")
    mix_id = env_id(scenarios)

    def _make() -> gym.Env:
        import vortex_env  # noqa: F401  (registers the ids in subprocesses)

        env = gym.make(f"vortex_env:{mix_id}", scenario=scenarios[0], **(env_kwargs or {}))
        overrides = {k: v for k, v in (env_kwargs or {}).items() if k in SCENARIO_FIELDS}
        env = ScenarioMix(env, scenarios, cycle, area_scale, overrides, episode_seed,
                          *(start or (0.0, "random")))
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
        kwargs = {k: hp[k] for k in SAC_KEYS if k in hp}
        policy_kwargs.pop("log_std_init", None)
        return SAC(hp.get("policy", "MlpPolicy"), venv, seed=seed, device="cpu", verbose=0,
                   policy_kwargs=policy_kwargs, tensorboard_log=tensorboard_log, **kwargs)
    kwargs = {k: hp[k] for k in PPO_KEYS if k in hp}
    return PPO(hp.get("policy", "MlpPolicy"), venv, seed=seed, device="cpu", verbose=0,
               policy_kwargs=policy_kwargs, tensorboard_log=tensorboard_log, **kwargs)
