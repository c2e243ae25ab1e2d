"""The SB3 callbacks of a training run (``train.training``): checkpoints, the best model's
sidecar files, the critic warm-up and frozen observation statistics for ``--init-from``.

Imports stable-baselines3: ``train.training`` imports this module only when a run starts.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from stable_baselines3.common.callbacks import BaseCallback

from train.training import save_model_files


class AtomicCheckpoint(BaseCallback):
    """Calls ``save(model)`` every ``freq`` steps (0: never); ``stop_requested`` (set by the
    SIGINT handler) ends training after the current step."""

    def __init__(self, freq: int, save: Callable[[Any], None]) -> None:
        super().__init__()
        self.freq, self.save = freq, save
        self.stop_requested = False

    def _on_step(self) -> bool:
        if self.freq and self.num_timesteps % self.freq < self.training_env.num_envs:
            self.save(self.model)
        return not self.stop_requested


class SaveBestSidecars(BaseCallback):
    """On a new best evaluation (after ``EvalCallback`` wrote ``<stem>.zip``): its VecNormalize
    statistics and a record (``record(model)`` plus the best mean return), so that the best
    model loads like the final one."""

    def __init__(self, stem: Path, record: Callable[[Any], dict[str, Any]]) -> None:
        super().__init__()
        self.stem, self.record = stem, record

    def _on_step(self) -> bool:
        record = {**self.record(self.model),
                  "best_mean_reward": float(self.parent.best_mean_reward)}
        save_model_files(self.stem, None, self.model.get_env(), record)
        return True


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
