"""``--best-by success``: the best model is the evaluation with the highest success rate, ties
broken by mean return (``train.callbacks.SuccessFirstEval``), against SB3's highest return.

A one-step toy env whose reward and ``is_success`` are the action's, and a scripted model
whose action changes from one evaluation to the next: the outcomes of five evaluations are
known by hand, so is which of them each rule picks.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.vec_env import DummyVecEnv

from train.callbacks import SuccessFirstEval
from train.training import TrainArgs

#: (return, completed) of the one episode of each evaluation, in order
OUTCOMES = [(5.0, False), (1.0, True), (3.0, True), (10.0, False), (3.0, True)]


class OneStep(gym.Env):
    """Action [return, success flag]: one step, its reward the first entry, ``is_success``
    whether the second is > 0."""

    observation_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    action_space = gym.spaces.Box(-100.0, 100.0, (2,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return np.zeros(1, np.float32), {}

    def step(self, action):
        info = {"is_success": bool(action[1] > 0)}
        return np.zeros(1, np.float32), float(action[0]), True, False, info


class Scripted:
    """A model whose action at the k-th evaluation is OUTCOMES[k]; ``saved`` lists the
    evaluations (0-based) at which the callback saved it as the best."""

    def __init__(self) -> None:
        self.env = DummyVecEnv([OneStep])
        self.logger = Logger(folder=None, output_formats=[])
        self.num_timesteps, self.k, self.saved = 0, -1, []

    def get_env(self):
        return self.env

    def get_vec_normalize_env(self):
        return None

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        r, ok = OUTCOMES[self.k]
        return np.array([[r, 1.0 if ok else -1.0]], np.float32), None

    def save(self, path) -> None:
        self.saved.append(self.k)


def run(cls, tmp_path) -> tuple[Scripted, EvalCallback]:
    model = Scripted()
    cb = cls(DummyVecEnv([OneStep]), n_eval_episodes=1, eval_freq=1,
             best_model_save_path=str(tmp_path), verbose=0, warn=False)
    cb.init_callback(model)
    for k in range(len(OUTCOMES)):
        model.k, model.num_timesteps = k, k + 1
        assert cb.on_step()
    return model, cb


def test_success_first_picks_the_best_return_among_the_completed_evaluations(tmp_path):
    model, cb = run(SuccessFirstEval, tmp_path)
    # new bests: #0 (the first), #1 (completed), #2 (completed, higher return); #3 returns
    # more but fails; #4 ties #2 and is not better
    assert model.saved == [0, 1, 2]
    assert cb.best_success_rate == 1.0 and cb.best_mean_reward == 3.0


def test_sb3s_rule_picks_the_highest_return(tmp_path):
    model, cb = run(EvalCallback, tmp_path)
    assert model.saved == [0, 3]  # #3's return 10 is the highest; it completes nothing
    assert cb.best_mean_reward == 10.0


def test_best_by_is_validated():
    with pytest.raises(ValueError, match="--best-by 'succes' is not one of"):
        TrainArgs(best_by="succes").validate()
