"""Policies by name: ``pid``, ``pid-paper``, ``pursuit``, a shipped model's name
(``ppo_default``, ...: :func:`shipped_models`), or a trained model file; all with ``predict()``.

A trained model is a stable-baselines3 ``.zip``; beside it may lie ``<stem>.vecnormalize.pkl``
(observation normalisation statistics) and ``<stem>.json`` (its run record: the algorithm,
whether it is a residual policy, the residual scale; :func:`model_algorithm`). Model files are
pickles: load only trusted ones.

The shipped models are the repository's ``models/`` folder; a wheel carries them as package data
in ``train/models/`` (pyproject.toml maps the one to the other), so their names resolve from any
folder, in a clone or not.
"""

from __future__ import annotations

import difflib
import json
import pickle
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from baselines import ControllerConfig, PIDPolicy, PursuitPolicy
from train.experiments.pid_pursuit import EXPERIMENT_POLICIES
from train.run_folder import sidecars

#: the policies known by name (the rest are model files); ``train.experiments`` adds its own
BUILTIN_POLICIES = ("pid", "pid-paper", "pursuit", *EXPERIMENT_POLICIES)
#: default bound on the residual correction, as a fraction of the action range [-]
RESIDUAL_SCALE = 0.3
#: the package's folder; in a wheel the shipped models are in its ``models/`` (package data)
_PACKAGE = Path(__file__).resolve().parent


def shipped_model_dir() -> Path:
    """The folder of the shipped models: ``train/models/`` of an installed wheel, else (a clone:
    a checkout or an editable install) the repository's ``models/``, beside ``train/``."""
    packaged = _PACKAGE / "models"
    if packaged.is_dir() or not (_PACKAGE.parent / "pyproject.toml").is_file():
        return packaged
    return _PACKAGE.parent / "models"


def shipped_models() -> dict[str, Path]:
    """The shipped models by name (the file's stem: ``ppo_default``, ``residual_default``, ...)
    -> their ``.zip``, whose sidecars lie beside it."""
    return {p.stem: p for p in sorted(shipped_model_dir().glob("*.zip"))}


def find_model(spec: str | Path) -> Path | None:
    """The model file ``spec`` names: a shipped model if it is one's name (from any folder),
    else ``spec`` as a path if it is a file; None if neither."""
    shipped = shipped_models().get(str(spec))
    if shipped is not None:
        return shipped
    path = Path(spec)
    return path if path.is_file() else None


def unknown_policy_error(spec: str | Path, flag: str = "--policy") -> ValueError:
    """The error for a ``spec`` that names no policy: it lists the shipped models' names and
    the named policies, with the nearest one as a hint."""
    names = list(shipped_models())
    near = difflib.get_close_matches(str(spec), names + list(BUILTIN_POLICIES), n=1)
    hint = f"; did you mean {near[0]!r}?" if near else ""
    return ValueError(f"{flag} {str(spec)!r}: no such model file, nor a shipped model's name "
                      f"(shipped models: {', '.join(names) or 'none found'}; named policies: "
                      f"{', '.join(BUILTIN_POLICIES)}){hint}")


def resolve_model(spec: str | Path, flag: str = "--policy") -> Path:
    """:func:`find_model`, or a ``ValueError`` naming ``flag`` and listing the allowed names."""
    path = find_model(spec)
    if path is None:
        raise unknown_policy_error(spec, flag)
    return path


def check_policy(spec: str, flag: str = "--policy") -> None:
    """A ``ValueError`` (naming ``flag``) unless ``spec`` is a named policy, a shipped model's
    name or a model file, the last two optionally with ``@N``: deciding every N control steps
    (``train.action_repeat.split_decision_rate``)."""
    from train.action_repeat import check_repeat, split_decision_rate

    if spec in BUILTIN_POLICIES:
        return
    base, every = split_decision_rate(spec)
    if every is not None:
        if base in BUILTIN_POLICIES:
            raise ValueError(f"{flag} {spec!r}: @N sets a learned model's decision rate; "
                             f"{base!r} decides on every control step")
        check_repeat(every, f"{flag} {spec!r}: N")
    resolve_model(base, flag)


class ResidualComposer:
    """Action = clip(PID action + scale * learned correction); the PID is ``PIDPolicy`` itself."""

    def __init__(self, pid: PIDPolicy, scale: float = RESIDUAL_SCALE) -> None:
        if not 0.0 < scale <= 1.0:
            raise ValueError(f"residual scale={scale!r} is out of range; allowed (0, 1]")
        self.pid, self.scale = pid, scale

    def compose(self, obs: np.ndarray, correction: np.ndarray,
                episode_start: np.ndarray | None = None) -> np.ndarray:
        """The PID's action for ``obs`` plus ``scale`` times the model's ``correction`` (both in
        the normalised action range), clipped to [-1, 1], as float32; ``episode_start`` resets
        the PID's state of the robots that start an episode."""
        base, _ = self.pid.predict(obs, episode_start=episode_start)
        return np.clip(base + self.scale * np.asarray(correction), -1.0, 1.0).astype(np.float32)


class LearnedPolicy:
    """An SB3 model with its normalisation (and residual PID), as one ``predict`` policy."""

    def __init__(self, model: Any, obs_rms: Any = None, clip_obs: float = 10.0,
                 epsilon: float = 1e-8, residual: ResidualComposer | None = None) -> None:
        self.model, self.obs_rms, self.clip_obs, self.epsilon = model, obs_rms, clip_obs, epsilon
        self.residual = residual

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        """``obs`` normalised as VecNormalize does at evaluation (``(obs - mean) /
        sqrt(var + epsilon)``, clipped to +-``clip_obs``); unchanged without statistics."""
        if self.obs_rms is None:
            return obs
        z = (obs - self.obs_rms.mean) / np.sqrt(self.obs_rms.var + self.epsilon)
        return np.clip(z, -self.clip_obs, self.clip_obs).astype(np.float32)

    def reset(self) -> None:
        """Forget the residual PID's state (a recurrent model's state is the caller's ``state``)."""
        if self.residual is not None:
            self.residual.pid.reset()

    def predict(self, observation: np.ndarray, state: Any = None,
                episode_start: np.ndarray | None = None, deterministic: bool = True
                ) -> tuple[np.ndarray, Any]:
        """The model's action for one observation or a batch, as SB3's ``predict``.

        The observation is normalised for the model; a residual policy adds the model's output
        as a correction to the PID's action. ``state`` and ``episode_start`` go to the model.
        """
        obs = np.asarray(observation, dtype=np.float32)
        action, state = self.model.predict(self.normalize(obs), state=state,
                                           episode_start=episode_start,
                                           deterministic=deterministic)
        if self.residual is not None:
            action = self.residual.compose(obs, action, episode_start)
        return action, state


def trained_env_kwargs(spec: str) -> dict[str, Any]:
    """The ``gymnasium.make`` kwargs a model was trained with (``train --env``, recorded in its
    ``.json``), so that it is evaluated on the env it acts in; ``{}`` for the PID or no record."""
    from train.action_repeat import split_decision_rate

    path = None if spec in BUILTIN_POLICIES else find_model(split_decision_rate(spec)[0])
    if path is None:
        return {}
    return dict(read_record(sidecars(path)[1]).get("env_kwargs") or {})


def read_record(path: Path) -> dict[str, Any]:
    """A model's run record (``{}`` if there is none); a ``ValueError`` naming the file if it
    is not a JSON object with a mapping ``env_kwargs`` and a numeric ``residual_scale``."""
    if not path.is_file():
        return {}
    try:
        record = json.loads(path.read_text())
    except (ValueError, UnicodeDecodeError) as exc:
        raise ValueError(f"run record {str(path)!r} is not valid JSON: {exc}") from exc
    if not isinstance(record, dict) or not isinstance(record.get("env_kwargs") or {}, dict) \
            or not isinstance(record.get("residual_scale", RESIDUAL_SCALE), (int, float)):
        raise ValueError(f"run record {str(path)!r}: expected an object with a mapping "
                         "'env_kwargs' and a number 'residual_scale'")
    return record


def model_algorithm(path: Path, record: dict[str, Any]) -> tuple[str, bool]:
    """``(algo, residual)`` of the model file ``path`` with the record ``record``.

    Read from the record (``algo`` and ``residual``, which every model saved by this package has:
    ``train.run_folder.save_model_files``); ``residual`` defaults to ``algo == "residual"``. Only
    a model without a record, or whose record has no ``algo`` (a bare SB3 ``.zip``), falls back to
    its file name: ``sac`` if the name contains "sac", else ``ppo``, and a residual policy if it
    contains "residual". A ``ValueError`` naming the record for an algorithm it does not know.
    """
    from train.extra_algos import model_class

    algo = record.get("algo")
    if not algo:  # no record: the file name is all there is
        return ("sac" if "sac" in path.name else "ppo"), bool(record.get(
            "residual", "residual" in path.name))
    try:
        model_class(algo)
    except ValueError as exc:
        raise ValueError(f"run record {str(sidecars(path)[1])!r}: {exc}") from None
    return str(algo), bool(record.get("residual", algo == "residual"))


def load_model(path: str | Path, env: Any, decide_every: int | None = None) -> LearnedPolicy:
    """Load a trained model (a file, or a shipped model's name) for ``env``; a clear
    ``ValueError`` if there is no such model, or it is corrupt or mismatched. It decides every
    ``decide_every`` control steps if given, else as it was trained (its record's
    ``action_repeat``)."""
    from train.action_repeat import RepeatPolicy, check_repeat
    from train.extra_algos import model_class
    from train.memory import MemoryObservation, MemoryPolicy, MemorySpec

    path = resolve_model(path)
    norm_path, record_path = sidecars(path)
    record = read_record(record_path)
    algo, residual = model_algorithm(path, record)
    cls = model_class(algo)
    memory, raw_env = MemorySpec.from_mapping(record.get("memory")), env
    try:
        repeat = check_repeat(record.get("action_repeat", 1))
    except ValueError as exc:
        raise ValueError(f"run record {str(record_path)!r}: {exc}") from None
    if decide_every is not None:
        repeat = check_repeat(decide_every, "decide_every")
    if memory.active:  # the model sees the observation with its memory entries
        env = MemoryObservation(env, memory)
    try:
        model = cls.load(str(path), device="cpu")
    except Exception as exc:  # zip, pickle or torch errors: all mean "not a usable model"
        raise ValueError(f"cannot load model {str(path)!r} as {cls.__name__}: {exc}") from exc
    if model.observation_space.shape != env.observation_space.shape:
        raise ValueError(f"model {str(path)!r} expects observations of shape "
                         f"{model.observation_space.shape}, the env gives "
                         f"{env.observation_space.shape}")
    if model.action_space.shape != env.action_space.shape:
        raise ValueError(f"model {str(path)!r} acts with shape {model.action_space.shape}, the env "
                         f"expects {env.action_space.shape}")
    obs_rms = clip = None
    if norm_path.is_file():
        with norm_path.open("rb") as f:
            try:
                vn = pickle.load(f)
                obs_rms, clip = vn.obs_rms, vn.clip_obs
            except Exception as exc:  # any unpickling failure: not usable statistics
                raise ValueError(f"cannot read the normalisation statistics "
                                 f"{str(norm_path)!r}: {exc}") from exc
    composer = (ResidualComposer(PIDPolicy(env), record.get("residual_scale", RESIDUAL_SCALE))
                if residual else None)
    policy = LearnedPolicy(model, obs_rms, clip if clip is not None else 10.0, residual=composer)
    if memory.active:
        policy = MemoryPolicy(policy, memory, raw_env, repeat)
    return RepeatPolicy(policy, repeat) if repeat > 1 else policy


def paper_loop_config() -> ControllerConfig:
    """The paper's loop taken literally (every addition off) with the shipped, tuned gains and
    heading-output limit: ``--policy pid-paper`` and the ablation's last row."""
    from baselines.tuned import TUNED

    return ControllerConfig.paper(floor_gains=TUNED.floor_gains, wall_gains=TUNED.wall_gains,
                                  heading_limit=TUNED.heading_limit)


def make_policy_factory(spec: str) -> tuple[str, Callable[[Any], Any]]:
    """``spec`` -> (name, factory(env) -> policy).

    ``spec`` is one of :data:`BUILTIN_POLICIES`, a shipped model's name or a model file (its
    name is the file's stem; the factory loads it for the env, see :func:`load_model`, and
    raises a ``ValueError`` that lists the names if ``spec`` is none of them). ``MODEL@N``: the
    model deciding every N control steps (its name ``stem@N``).
    """
    from train.action_repeat import split_decision_rate

    if spec == "pid":
        return "pid", lambda env: PIDPolicy(env)
    if spec == "pid-paper":
        cfg = paper_loop_config()
        return "pid-paper", lambda env: PIDPolicy(env, cfg)
    if spec == "pursuit":  # baselines.PursuitPolicy: fast in-place turns (not the paper's)
        return "pursuit", lambda env: PursuitPolicy(env)
    if spec in EXPERIMENT_POLICIES:  # e.g. pid+pursuit (train.experiments.pid_pursuit)
        return spec, EXPERIMENT_POLICIES[spec]
    base, every = split_decision_rate(spec)
    if every is not None:
        check_policy(spec, "policy")  # pid@4, a rate out of range: an error that names the spec
        return f"{Path(base).stem}@{every}", lambda env: load_model(base, env, every)
    return Path(spec).stem, lambda env: load_model(spec, env)


def load_policy(spec: str, env: Any) -> Any:
    """The policy ``spec`` names, for ``env``, with SB3's ``predict()``: ``"pid"`` (and the
    other :data:`BUILTIN_POLICIES`), a shipped model's name (``"ppo_default"``, ...:
    :func:`shipped_models`) or a model file's path. A shipped name works from any folder."""
    return make_policy_factory(spec)[1](env)
