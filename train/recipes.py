"""Hyperparameter files, the recipes in ``train/hyperparams/``: reading them (with their
``base`` files), checking every key's type and range, and the settings derived from them (the
start mix, the action repeat, the memory entries).

Imports no RL library: a bad file is a ``ValueError`` naming the file and the key before any
model is built.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import yaml

from train.action_repeat import MAX_REPEAT
from train.env_ids import ENV_IDS, env_id
from train.extra_algos import (
    ALGO_KEYS,
    CONTRIB_ALGOS,
    POLICY_KEYS,
    check_algo_hyperparams,
    check_extra_hyperparam,
)
from train.memory import MEMORY_KEYS, MemorySpec
from vortex_env.envs.start import MAX_START_LAG, MAX_YAW_JITTER, START_KINDS

ALGOS = ("ppo", "sac", "residual", *CONTRIB_ALGOS)
HYPERPARAMS_DIR = Path(__file__).resolve().parent / "hyperparams"
#: PPO deciding on every control step (ppo.yaml without its action repeat): imitate's default
EVERY_STEP_HYPERPARAMS = HYPERPARAMS_DIR / "ppo_every_step.yaml"
#: keys of the YAML files that are not arguments of the SB3 algorithm
NON_ALGO_KEYS = ("n_envs", "vec_env", "train_env", "area_scale", "policy", "net_arch",
                 "log_std_init", "normalize_reward", "residual_scale", "critic_warmup_steps",
                 "freeze_obs_normalization", "rsi_prob", "rsi_start", "rsi_yaw_jitter",
                 "rsi_yaw_jitter_end", "rsi_yaw_anneal_steps", "rsi_lag", "action_repeat",
                 "learning_rate_final", "symmetric_policy",
                 *MEMORY_KEYS)
#: ``vec_env`` values: SB3's DummyVecEnv (envs stepped in turn, in this process), SubprocVecEnv
#: (one process per env), or ``train.vec_envs.GroupedSubprocVecEnv`` (the envs shared among two
#: worker processes, each stepping its share in turn; the same episodes as ``dummy``)
VEC_ENVS = ("dummy", "subproc", "grouped")
PPO_KEYS = ("learning_rate", "n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda",
            "clip_range", "ent_coef", "vf_coef", "max_grad_norm", "use_sde", "sde_sample_freq")
SAC_KEYS = ("learning_rate", "buffer_size", "learning_starts", "batch_size", "tau", "gamma",
            "train_freq", "gradient_steps")

#: keys whose value is an integer >= 1, and keys whose value is a number
INT_KEYS = ("n_envs", "n_steps", "batch_size", "n_epochs", "buffer_size", "train_freq",
            "gradient_steps", "critic_warmup_steps", "frame_stack", "action_repeat",
            "rsi_yaw_anneal_steps")
NUMBER_KEYS = ("learning_rate", "learning_rate_final", "gamma", "gae_lambda", "clip_range",
               "ent_coef", "vf_coef",
               "max_grad_norm", "log_std_init", "residual_scale", "tau", "learning_starts",
               "rsi_prob", "rsi_yaw_jitter", "rsi_yaw_jitter_end", "rsi_lag",
               "memory_ct_integral_s",
               "fine_cross_track_m", "fine_heading_rad", "lookahead_direction_m",
               "cross_track_observer_s", "memory_ct_integral_band_m", "fine_integral_s")


#: allowed ranges (lo, hi, lo excluded?) of the keys SB3 would take without complaint, or
#: reject with an error that names neither the key nor the file
RANGES: dict[str, tuple[float, float, bool]] = {
    "learning_rate": (0.0, 1.0, True), "learning_rate_final": (0.0, 1.0, False),
    "gamma": (0.0, 1.0, True), "gae_lambda": (0.0, 1.0, False),
    "clip_range": (0.0, 1.0, True), "ent_coef": (0.0, 1.0, False), "vf_coef": (0.0, 10.0, False),
    "max_grad_norm": (0.0, 1e3, True), "log_std_init": (-20.0, 2.0, False),
    "tau": (0.0, 1.0, True), "residual_scale": (0.0, 1.0, True), "n_steps": (2, 1e7, False),
    "n_envs": (1, 256, False), "batch_size": (1, 1e7, False), "n_epochs": (1, 1e4, False),
    "learning_starts": (0, 1e9, False), "critic_warmup_steps": (1, 1e9, False),
    "rsi_prob": (0.0, 1.0, False), "rsi_yaw_jitter": (0.0, MAX_YAW_JITTER, False),
    "rsi_yaw_jitter_end": (0.0, MAX_YAW_JITTER, False), "rsi_yaw_anneal_steps": (1, 1e10, False),
    "rsi_lag": (0.0, MAX_START_LAG, False),
    "memory_prev_actions": (0, 8, False),
    "memory_ct_integral_s": (0.0, 60.0, False), "frame_stack": (1, 8, False),
    "action_repeat": (1, MAX_REPEAT, False),
    "fine_cross_track_m": (0.0, 0.1, False), "fine_heading_rad": (0.0, 0.5, False),
    "lookahead_direction_m": (0.0, 0.1, False), "cross_track_observer_s": (0.0, 10.0, False),
    "memory_ct_integral_band_m": (0.0, 0.1, False), "fine_integral_s": (0.0, 60.0, False),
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
    if key in ("normalize_reward", "freeze_obs_normalization", "use_sde",
               "symmetric_policy", "memory_ct_integral_reset") and not isinstance(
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
    if key == "hide_entries":  # MemorySpec names the allowed indices
        try:
            MemorySpec.from_mapping({key: value})
        except ValueError as exc:
            raise ValueError(f"{where}: {exc}") from None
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
    if hp.get("symmetric_policy") and (algo != "ppo" or hp.get("use_sde")
                                       or hp.get("policy", "MlpPolicy") != "MlpPolicy"):
        raise ValueError(f"{path}: symmetric_policy is for --algo ppo with its MlpPolicy and "
                         f"without gSDE (use_sde: false); this file: --algo {algo}, policy "
                         f"{hp.get('policy', 'MlpPolicy')}, use_sde {bool(hp.get('use_sde'))}")
    if algo == "residual" and action_repeat(hp) != 1:
        raise ValueError(f"{path}: action_repeat is not for residual (its PID acts on every "
                         "control step)")
    try:  # the memory keys together (one needs another: cross_track_observer_s)
        memory = MemorySpec.from_mapping(hp)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None
    if algo == "residual" and memory.active:
        raise ValueError(f"{path}: the memory keys ({', '.join(MEMORY_KEYS)}) are not for "
                         "residual (its PID acts on the env's own observation)")
    check_algo_hyperparams(str(path), algo, hp)
    try:
        yaw_jitter_schedule(hp)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None
    if hp.get("vec_env", "dummy") not in VEC_ENVS:
        raise ValueError(f"{path}: vec_env={hp['vec_env']!r} must be one of {list(VEC_ENVS)}")
    return hp


def hyperparams_section(scenarios: tuple[str, ...]) -> str:
    """The section of a hyperparameter file that applies to a mix: the env id its presets share
    (``train.env_ids.env_id``), else ``default``."""
    return env_id(scenarios, mixed="default")


def start_mix(hp: dict[str, Any]) -> tuple[float, str, float | None, float | None] | None:
    """``(rsi_prob, rsi_start, rsi_yaw_jitter, rsi_lag)`` of the hyperparameters (the jitter
    [rad] and the lag [m] None when not set: the env's defaults), None without ``rsi_prob``."""
    if not hp.get("rsi_prob"):
        return None
    jitter, lag = hp.get("rsi_yaw_jitter"), hp.get("rsi_lag")
    return (float(hp["rsi_prob"]), str(hp.get("rsi_start", "random")),
            None if jitter is None else float(jitter), None if lag is None else float(lag))


def action_repeat(hp: dict[str, Any]) -> int:
    """Control steps per decision (``train.action_repeat``; 1: off)."""
    return int(hp.get("action_repeat", 1))


def memory_spec(hp: dict[str, Any]) -> MemorySpec:
    """The memory entries the hyperparameters ask for (``train.memory``)."""
    return MemorySpec.from_mapping(hp)


def yaw_jitter_schedule(hp: dict[str, Any]) -> tuple[float, float, int] | None:
    """``(start [rad], end [rad], decisions)`` of a narrowing heading jitter of the drawn starts
    (a lean curriculum), None without ``rsi_yaw_jitter_end``: the jitter goes linearly from
    ``rsi_yaw_jitter`` to ``rsi_yaw_jitter_end`` over the first ``rsi_yaw_anneal_steps``
    decisions of the run (all envs together: SB3's ``num_timesteps``), then stays there
    (``train.callbacks.YawJitterSchedule``). A ``ValueError`` names the key a schedule lacks."""
    if "rsi_yaw_jitter_end" not in hp and "rsi_yaw_anneal_steps" not in hp:
        return None
    missing = [k for k in ("rsi_yaw_jitter", "rsi_yaw_jitter_end", "rsi_yaw_anneal_steps")
               if k not in hp]
    if not hp.get("rsi_prob"):
        missing.insert(0, "rsi_prob")
    if missing:
        raise ValueError(f"a narrowing start jitter (rsi_yaw_jitter -> rsi_yaw_jitter_end over "
                         f"rsi_yaw_anneal_steps) needs {', '.join(missing)} set too (rsi_prob "
                         f"> 0: the drawn starts it applies to)")
    return (float(hp["rsi_yaw_jitter"]), float(hp["rsi_yaw_jitter_end"]),
            int(hp["rsi_yaw_anneal_steps"]))
