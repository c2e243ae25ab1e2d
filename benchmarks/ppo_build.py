"""SB3 PPO on the main job's four-preset mix, built as ``train.training`` builds it: the shared
set-up of ``bench_env.py``'s ``ppo_fps`` and ``ppo_settings.py``'s settings."""

from __future__ import annotations

from typing import Any


def build_ppo(hp: dict[str, Any], vec_env_cls: type | None = None,
              vec_env_kwargs: dict | None = None) -> tuple[Any, Any, int]:
    """``(model, venv, repeat)`` for hyperparameters ``hp`` (a loaded PPO file's section):
    ``hp["n_envs"]`` envs of the mix (``area_scale``, ``train_env`` and ``action_repeat`` from
    ``hp``) in ``vec_env_cls`` (default: the class ``hp["vec_env"]`` names), seed 0, under
    ``VecNormalize``; ``repeat`` is the control steps per decision."""
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    from train.algorithms import DEFAULT_MIX, build_model, make_env_fn, vec_env_class
    from train.recipes import action_repeat

    repeat = action_repeat(hp)
    fn = make_env_fn(DEFAULT_MIX, env_kwargs=hp.get("train_env"),
                     area_scale=hp.get("area_scale"), repeat=repeat)
    venv = make_vec_env(fn, n_envs=int(hp.get("n_envs", 1)), seed=0,
                        vec_env_cls=vec_env_cls or vec_env_class(hp),
                        vec_env_kwargs=vec_env_kwargs)
    venv = VecNormalize(venv, norm_obs=True, norm_reward=bool(hp.get("normalize_reward", True)),
                        gamma=float(hp.get("gamma", 0.99)))
    return build_model("ppo", venv, hp, 0), venv, repeat
