"""Closed-loop physical checks through the env, against hand-computed expectations."""

import math

import gymnasium as gym
import numpy as np


def test_floor_zero_action_robot_stays_put():
    env = gym.make("vortex_env:VortexPulse-v0")
    _, info = env.reset(seed=0)
    p0 = info["position"]
    for _ in range(250):  # 5 s
        _, _, term, _, info = env.step(np.zeros(2, dtype=np.float32))
        assert not term
    assert np.hypot(*(info["position"] - p0)) < 1e-3


def test_ceiling_agent_throttle_zero_detaches_within_1s():
    env = gym.make("vortex_env:VortexSawtooth-v0", adhesion="agent")
    env.reset(seed=0)
    steps = 0
    for _ in range(50):  # 1 s
        _, _, term, _, info = env.step(np.array([0.0, 0.0, -1.0], dtype=np.float32))
        steps += 1
        if term:
            break
    # F_VA decays from 36 N (tau 0.1 s, delay 0.03 s) below m g = 21.7 N after ~0.08 s
    assert term and info["termination_reason"] == "detached" and steps * 0.02 <= 1.0


def test_start_attached_at_f_ref():
    _, info = gym.make("vortex_env:VortexSawtooth-v0").reset(seed=0)
    assert info["adhesion_ref"] == __import__("pytest").approx(2.21 * 9.81 * 1.66, abs=0.3)
    assert abs(info["adhesion_force"] - 2.21 * 9.81 * 1.66) < 0.05
    assert math.isclose(info["throttle"], (2.21 * 9.81 * 1.66 / 70) ** (2 / 3), rel_tol=1e-6)


def test_wheel_loads_are_set_at_reset():
    _, info = gym.make("vortex_env:VortexPulse-v0").reset(seed=0)
    # floor, no adhesion: each wheel carries m g / 4 = 5.42 N, none lifted
    assert info["wheels_lifted"] == 0
    assert info["normal_force"] == __import__("pytest").approx(2.21 * 9.81, rel=1e-3)
