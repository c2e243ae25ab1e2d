"""train.experiments.noise_gain: an input's noise and the steering's gradient by hand, and the
shipped PPO's steering spread predicted from its inputs' noise within a tenth of the measured."""

import math

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3 import PPO

from train.experiments.noise_gain import entry_noise, learned_core, main, steering_gradients


def test_entry_noise_by_hand():
    x = np.array([[0.0, 5.0, 0.0], [1.0, 5.0, 0.1], [0.0, 5.0, 0.2], [1.0, 5.0, 0.3],
                  [0.0, 5.0, 0.4]])
    on = np.ones(5, dtype=bool)
    # column 0 changes by +1, -1, +1, -1: std 1, white noise of std 1 / sqrt 2; a constant and
    # a steady ramp (a signal, not noise) have none
    np.testing.assert_allclose(entry_noise(x, on), [1 / math.sqrt(2), 0.0, 0.0], atol=1e-12)
    # the last decision off the scan line: the changes +1, -1, +1 (std sqrt(8) / 3)
    on[-1] = False
    assert entry_noise(x, on)[0] == pytest.approx(2.0 / 3.0, rel=1e-12)
    with pytest.raises(ValueError, match="1 pairs of consecutive decisions"):
        entry_noise(x, np.array([True, True, False, False, False]))


class _Box(gym.Env):
    observation_space = gym.spaces.Box(-1.0, 1.0, (3,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)

    def reset(self, *, seed=None, options=None):
        return np.zeros(3, dtype=np.float32), {}

    def step(self, action):
        return np.zeros(3, dtype=np.float32), 0.0, False, False, {}


def test_steering_gradient_of_a_linear_policy_is_its_weight_difference():
    model = PPO("MlpPolicy", _Box(), policy_kwargs={"net_arch": []}, device="cpu")
    w = th.tensor([[0.5, -1.0, 2.0], [1.5, 1.0, -2.0]])
    with th.no_grad():
        model.policy.action_net.weight.copy_(w)
        model.policy.action_net.bias.zero_()
    inputs = np.random.default_rng(0).uniform(-1, 1, (4, 3))
    grad = steering_gradients(model.policy, inputs)
    np.testing.assert_allclose(grad, np.tile([1.0, 2.0, -4.0], (4, 1)), atol=1e-6)


def test_the_pid_has_no_network():
    from baselines import PIDPolicy
    from train.evaluate import make_env

    with pytest.raises(ValueError, match="PIDPolicy is not a learned model"):
        learned_core(PIDPolicy(make_env("paper-pulse-floor")))


def test_shipped_ppo_steering_spread_is_predicted_by_its_inputs_noise(capsys):
    main(["--policies", "ppo_default"])
    out = capsys.readouterr().out
    head = next(line for line in out.splitlines() if "steering spread predicted" in line)
    predicted = float(head.split("predicted ")[1].split(",")[0])
    measured = float(head.split("measured ")[1])
    assert measured > 0.05  # it does steer on its noise
    assert predicted == pytest.approx(measured, rel=0.1)
    rows = [line for line in out.splitlines() if line.startswith("| ") and "entry" not in line]
    top = {int(r.split("|")[1]) for r in rows[:2]}
    assert top == {8, 12}  # the heading error's bearing and the gyro (docs/TRAINING.md)
