"""A policy that follows the path must score clearly better than one that ignores it."""

import math

import gymnasium as gym
import numpy as np

from vortex_env.envs import observation as O


def _episode_return(policy, steps=1500):
    env = gym.make("vortex_env:VortexPulse-v0", noise=False)
    obs, _ = env.reset(seed=0)
    total = 0.0
    for _ in range(steps):
        obs, r, term, trunc, _ = env.step(policy(obs))
        total += r
        if term or trunc:
            break
    return total


def drive_at_reference(obs):
    """Steer at p_ref with a proportional law; drive when roughly aligned."""
    e = math.atan2(obs[1], obs[0])
    fwd = 0.35 if abs(e) < 0.3 else 0.0
    return np.clip(np.array([fwd - 0.8 * e, fwd + 0.8 * e], dtype=np.float32), -1, 1)


def spin(obs):
    return np.array([-0.5, 0.5], dtype=np.float32)


def test_following_the_path_beats_spinning():
    follow, spinning = _episode_return(drive_at_reference), _episode_return(spin)
    assert follow > spinning + 100.0, (follow, spinning)


def test_reward_is_weighted_sum_of_terms():
    env = gym.make("vortex_env:VortexSawtooth-v0")
    env.reset(seed=0)
    _, r, _, _, info = env.step(np.array([0.2, 0.2], dtype=np.float32))
    cfg = env.unwrapped.reward_cfg
    assert r == sum(getattr(cfg, k) * v for k, v in info["rewards"].items())
    assert O.SIZE == env.observation_space.shape[0]
