"""Closed-loop physical checks through the env, against hand-computed expectations."""

import math

import gymnasium as gym
import numpy as np
import pytest


def test_floor_zero_action_robot_stays_put():
    env = gym.make("vortex_env:VortexPulse-v0")
    _, info = env.reset(seed=0)
    p0 = info["position"]
    for _ in range(250):  # 5 s
        _, _, term, _, info = env.step(np.zeros(2, dtype=np.float32))
        assert not term
    assert np.hypot(*(info["position"] - p0)) < 1e-3


@pytest.mark.parametrize(("tether", "hand_step"), [("none", 5), ("lumped", 4)])
def test_ceiling_agent_throttle_zero_detaches_at_the_hand_step(tether, hand_step):
    """Throttle 0 from the first step on the ceiling (SPEC §1-2): F_VA holds F0 = F_ref =
    1.66 m g = 35.99 N for the 0.03 s delay, then decays with tau = 0.1 s:
    F(t) = F0 exp(-(t - 0.03) / 0.1) (the EDF integrates this exactly at its 5 ms step).
    N = F_VA + m g cos(180 deg) - (cable hanging off) = F_VA - m g - pull.

    No tether: N <= 0 once F(t) <= m g, t = 0.03 + 0.1 ln 1.66 = 0.0807 s. The termination is
    checked at the end of each 0.02 s control step: step 4 (t = 0.08 s) has
    F = 1.66 e^-0.5 m g = 1.0068 m g = 21.83 N > 21.68 N, still attached; step 5
    (t = 0.10 s) has 1.66 e^-0.7 m g = 0.824 m g: detached.
    Lumped tether: the 0.3 m ceiling sag of 0.06 kg/m cable pulls 0.177 N off the surface, more
    than step 4's margin 21.83 - 21.68 = 0.148 N: detached one step earlier, at step 4."""
    env = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal", adhesion="agent",
                   tether=tether)
    env.reset(seed=0)
    mg = 2.21 * 9.81
    pull = 0.3 * 0.06 * 9.81 if tether == "lumped" else 0.0
    steps = 0
    for _ in range(50):  # 1 s
        _, _, term, _, info = env.step(np.array([0.0, 0.0, -1.0], dtype=np.float32))
        steps += 1
        t = 0.02 * steps
        f_hand = 1.66 * mg * math.exp(-max(t - 0.03, 0.0) / 0.1)
        assert info["adhesion_force"] == pytest.approx(f_hand, rel=1e-6), steps
        assert info["normal_force"] == pytest.approx(f_hand - mg - pull, abs=1e-6), steps
        if term:
            break
    assert term and info["termination_reason"] == "detached"
    assert steps == hand_step
    assert 0.03 + 0.1 * math.log(1.66) == pytest.approx(0.0807, abs=1e-4)


def test_start_attached_at_f_ref():
    _, info = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal").reset(seed=0)
    assert info["adhesion_ref"] == __import__("pytest").approx(2.21 * 9.81 * 1.66, abs=0.3)
    assert abs(info["adhesion_force"] - 2.21 * 9.81 * 1.66) < 0.05
    assert math.isclose(info["throttle"], (2.21 * 9.81 * 1.66 / 70) ** (2 / 3), rel_tol=1e-6)


def test_wheel_loads_are_set_at_reset():
    _, info = gym.make("vortex_env:VortexPulse-v0").reset(seed=0)
    # floor, no adhesion: each wheel carries m g / 4 = 5.42 N, none lifted
    assert info["wheels_lifted"] == 0
    assert info["normal_force"] == __import__("pytest").approx(2.21 * 9.81, rel=1e-3)
