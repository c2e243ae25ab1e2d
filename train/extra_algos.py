"""TQC, CrossQ and recurrent PPO (sb3-contrib) beside PPO and SAC: their hyperparameter keys,
their construction, and the model class of every ``--algo`` (for loading a saved model).

Imports stable-baselines3 and sb3-contrib only inside the functions: ``train.recipes`` and
``train.policies`` import this module at start-up.
"""

from __future__ import annotations

from typing import Any

#: the algorithms this module builds (``train.algorithms.build_model`` hands them here)
CONTRIB_ALGOS = ("tqc", "crossq", "recurrent_ppo")
#: off-policy algorithms: a replay buffer, no return normalisation by default, no --init-from
OFF_POLICY = ("sac", "tqc", "crossq")
#: keyword arguments of each algorithm's constructor read from a hyperparameter file
TQC_KEYS = ("learning_rate", "buffer_size", "learning_starts", "batch_size", "tau", "gamma",
            "train_freq", "gradient_steps", "top_quantiles_to_drop_per_net")
CROSSQ_KEYS = ("learning_rate", "buffer_size", "learning_starts", "batch_size", "gamma",
               "train_freq", "gradient_steps", "policy_delay")
RECURRENT_PPO_KEYS = ("learning_rate", "n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda",
                      "clip_range", "ent_coef", "vf_coef", "max_grad_norm")
ALGO_KEYS: dict[str, tuple[str, ...]] = {"tqc": TQC_KEYS, "crossq": CROSSQ_KEYS,
                                         "recurrent_ppo": RECURRENT_PPO_KEYS}
#: keys that go to the policy's constructor (``policy_kwargs``), per algorithm
POLICY_KEYS: dict[str, tuple[str, ...]] = {
    "tqc": ("n_quantiles", "n_critics", "qf_net_arch"),
    "crossq": ("n_critics", "qf_net_arch"),
    "recurrent_ppo": ("lstm_hidden_size", "n_lstm_layers", "shared_lstm", "enable_critic_lstm"),
}
#: the policy each algorithm gets when the file names none
DEFAULT_POLICY = {"tqc": "MlpPolicy", "crossq": "MlpPolicy", "recurrent_ppo": "MlpLstmPolicy"}
#: integer keys (with the smallest value allowed), boolean keys
INT_KEYS = {"n_quantiles": 1, "n_critics": 1, "top_quantiles_to_drop_per_net": 0,
            "policy_delay": 1, "lstm_hidden_size": 1, "n_lstm_layers": 1}
BOOL_KEYS = ("shared_lstm", "enable_critic_lstm")


def algo_kwargs(keys: tuple[str, ...], hp: dict[str, Any]) -> dict[str, Any]:
    """The constructor's keyword arguments among ``keys`` in ``hp``; with ``learning_rate_final``
    the learning rate is SB3's ``LinearSchedule`` from ``learning_rate`` (which the file must
    then set: ``check_algo_hyperparams``) down to it over the run's ``--timesteps`` (a run
    that ``--max-minutes`` stops early ends above it; a resumed run goes on along the schedule
    it was saved with)."""
    kwargs = {k: hp[k] for k in keys if k in hp}
    if "learning_rate_final" in hp:
        from stable_baselines3.common.utils import LinearSchedule

        kwargs["learning_rate"] = LinearSchedule(float(hp["learning_rate"]),
                                                 float(hp["learning_rate_final"]), 1.0)
    return kwargs


def check_extra_hyperparam(where: str, key: str, value: Any) -> None:
    """The type and range of a key of this module (``where`` names the file); others pass."""
    if key in INT_KEYS:
        lo = INT_KEYS[key]
        if isinstance(value, bool) or not isinstance(value, int) or value < lo:
            raise ValueError(f"{where}: {key}={value!r} must be an integer >= {lo}")
    if key in BOOL_KEYS and not isinstance(value, bool):
        raise ValueError(f"{where}: {key}={value!r} must be true or false")
    if key == "qf_net_arch" and not (isinstance(value, list) and value and all(
            isinstance(v, int) and not isinstance(v, bool) and v >= 1 for v in value)):
        raise ValueError(f"{where}: qf_net_arch={value!r} must be a list of layer widths >= 1")


def check_algo_hyperparams(where: str, algo: str, hp: dict[str, Any]) -> None:
    """Combinations one key alone does not show: TQC's dropped quantiles must leave some; a
    final learning rate needs the rate it starts from (the algorithms' defaults differ)."""
    if "learning_rate_final" in hp and "learning_rate" not in hp:
        raise ValueError(f"{where}: learning_rate_final needs learning_rate, the rate the "
                         "schedule starts from")
    if algo == "tqc":
        n_q = int(hp.get("n_quantiles", 25))
        drop = int(hp.get("top_quantiles_to_drop_per_net", 2))
        if drop >= n_q:
            raise ValueError(f"{where}: top_quantiles_to_drop_per_net={drop} is out of range; "
                             f"allowed [0, n_quantiles - 1] = [0, {n_q - 1}]")


def model_class(algo: str):
    """The SB3 / sb3-contrib class a model of ``algo`` is saved as (``residual``: PPO)."""
    if algo in ("ppo", "residual"):
        from stable_baselines3 import PPO

        return PPO
    if algo == "sac":
        from stable_baselines3 import SAC

        return SAC
    if algo == "tqc":
        from sb3_contrib import TQC

        return TQC
    if algo == "crossq":
        from sb3_contrib import CrossQ

        return CrossQ
    if algo == "recurrent_ppo":
        from sb3_contrib import RecurrentPPO

        return RecurrentPPO
    raise ValueError(f"algo {algo!r} is not one of ['ppo', 'sac', 'residual', "
                     f"{', '.join(repr(a) for a in CONTRIB_ALGOS)}]")


def build_contrib_model(algo: str, venv: Any, hp: dict[str, Any], seed: int,
                        tensorboard_log: str | None = None):
    """The sb3-contrib model for ``algo`` (one of ``CONTRIB_ALGOS``) on ``venv``."""
    net = list(hp.get("net_arch", [64, 64]))
    policy_kwargs: dict[str, Any] = {}
    if algo == "recurrent_ppo":
        policy_kwargs["net_arch"] = net
        if "log_std_init" in hp:
            policy_kwargs["log_std_init"] = float(hp["log_std_init"])
    else:  # actor and critics: the critics may be wider (qf_net_arch)
        policy_kwargs["net_arch"] = {"pi": net, "qf": list(hp.get("qf_net_arch", net))}
    for key in POLICY_KEYS[algo]:
        if key in hp and key != "qf_net_arch":
            policy_kwargs[key] = hp[key]
    kwargs = algo_kwargs(ALGO_KEYS[algo], hp)
    return model_class(algo)(hp.get("policy", DEFAULT_POLICY[algo]), venv, seed=seed,
                             device="cpu", verbose=0, policy_kwargs=policy_kwargs,
                             tensorboard_log=tensorboard_log, **kwargs)
