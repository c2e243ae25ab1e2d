"""PPO fine-tuning from an imitation (``train --init-from`` with a DAgger model): the
``critic_warmup_steps`` and ``freeze_obs_normalization`` hyperparameters as SB3 callbacks
(``models/ppo_from_distilled``: ``train/hyperparams/ppo_from_distilled.yaml``, docs/TRAINING.md).

Imports stable-baselines3: ``train.training`` imports this module only when a run starts.
"""

from __future__ import annotations

from typing import Any

from stable_baselines3.common.callbacks import BaseCallback


def fine_tune_callbacks(hp: dict[str, Any], venv_norm: Any) -> tuple[list, list]:
    """The callbacks the hyperparameters ``hp`` ask for, as ``(first, later)``: ``first`` go at
    the head of the run's ``CallbackList`` (before the callbacks that save, so that every save
    holds the kept statistics), ``later`` after the checkpoint callback. ``venv_norm``: the
    training ``VecNormalize`` (None: no observation statistics to keep)."""
    first, later = [], []
    if hp.get("freeze_obs_normalization") and venv_norm is not None:
        first.append(FreezeObsNormalization(venv_norm.obs_rms))
    if hp.get("critic_warmup_steps"):
        later.append(CriticWarmup(int(hp["critic_warmup_steps"])))
    return first, later


class CriticWarmup(BaseCallback):
    """The updates on the first ``steps`` timesteps of a run (rollouts that end at or before
    it) train the value function only: the actor's parameters (policy network, action head,
    log-std) are frozen, then released.

    For ``--init-from`` a model whose actor is good but whose critic is not (an imitation:
    ``train.imitation`` fits the actor only): PPO's first updates with an untrained critic
    follow noise advantages and can undo what the actor knew.
    """

    def __init__(self, steps: int) -> None:
        super().__init__()
        self.steps = steps
        self.frozen = False

    def _actor_parameters(self) -> list:
        pol = self.model.policy
        return [*pol.mlp_extractor.policy_net.parameters(), *pol.action_net.parameters(),
                pol.log_std]

    def _set_frozen(self, frozen: bool) -> None:
        for p in self._actor_parameters():
            p.requires_grad_(not frozen)
            p.grad = None
        self.frozen = frozen

    def _on_training_start(self) -> None:  # a resumed run inside the warm-up stays in it
        self._set_frozen(self.num_timesteps < self.steps)

    def _on_rollout_end(self) -> None:  # before each update
        if self.frozen and self.num_timesteps > self.steps:
            self._set_frozen(False)

    def _on_training_end(self) -> None:
        if self.frozen:
            self._set_frozen(False)

    def _on_step(self) -> bool:
        return True


class FreezeObsNormalization(BaseCallback):
    """Keeps VecNormalize observation statistics ``rms`` at their values when the callback is
    made (as loaded, before ``learn()``'s first reset updates them): after every step they are
    set back, so every save holds them exactly (a step's own observations were normalised with
    them updated by that one batch of ``n_envs`` samples). The return statistics still update.
    Put it first in a ``CallbackList``, before the callbacks that save.
    """

    def __init__(self, rms) -> None:
        super().__init__()
        self.rms, self.saved = rms, (rms.mean.copy(), rms.var.copy(), rms.count)

    def _restore(self) -> None:  # in place: the eval env shares the object
        rms = self.rms
        rms.mean, rms.var, rms.count = self.saved[0].copy(), self.saved[1].copy(), self.saved[2]

    def _on_training_start(self) -> None:
        self._restore()

    def _on_step(self) -> bool:
        self._restore()
        return True
