"""The tether inside the env: twist bookkeeping, its limits, and the chain through an episode."""

import math

import gymnasium as gym
import numpy as np
import pytest

from baselines import PIDPolicy
from train.evaluate import make_env, rollout


def test_full_circle_gives_two_pi_of_twist():
    # "progress" reference: p_ref waits, so spinning on the spot does not lose the path
    env = gym.make("vortex_env:VortexPulse-v0", noise=False, tether="none", reference="progress")
    env.reset(seed=0)
    info = {}
    for _ in range(2000):
        _, _, term, _, info = env.step(np.array([-0.8, 0.8], dtype=np.float32))
        if info["tether_twist"] >= 2 * math.pi * 0.999 or term:
            break
    # spin until one full turn: the net yaw is 2 pi (+ at most one control step of yaw)
    step_yaw = abs(env.unwrapped.world.robot.body.angular_velocity) * 0.02
    assert info["tether_twist"] == pytest.approx(2 * math.pi, abs=max(step_yaw, 0.02 * 2 * math.pi))


def test_twist_limit_ends_the_episode():
    env = gym.make("vortex_env:VortexPulse-v0", noise=False, reference="progress",
                   physics={"tether": {"twist_limit": math.pi}})
    env.reset(seed=0)
    for _ in range(3000):
        _, _, term, _, info = env.step(np.array([-0.5, 0.5], dtype=np.float32))
        if term:
            break
    assert info["termination_reason"] == "tether_twist"
    assert abs(info["tether_twist"]) > math.pi
    env = gym.make("vortex_env:VortexPulse-v0", noise=False, reference="progress", tether="none",
                   physics={"tether": {"twist_limit": math.pi}})
    env.reset(seed=0)
    for _ in range(600):  # 12 s of spinning in place
        _, _, term, _, info = env.step(np.array([-0.5, 0.5], dtype=np.float32))
        assert not term  # no cable to twist
    assert abs(info["tether_twist"]) > 1.5 * math.pi  # well past the limit, still counted


def test_overstretch_ends_the_episode():
    # anchor 0.5 m above the pulse area at (1.0, 1.4); start A1' at (-0.25, 0.15), 1.768 m away.
    # A 1.78 m cable: reversing away from the anchor stretches it within a few cm.
    env = gym.make("vortex_env:VortexPulse-v0", noise=False, reference="progress",
                   physics={"tether": {"length": 1.78, "overstretch": 0.002}})
    env.reset(seed=0)
    for _ in range(500):
        _, _, term, _, info = env.step(np.array([-1.0, -1.0], dtype=np.float32))
        if term:
            break
    assert info["termination_reason"] == "tether_overstretch"
    # k = 5000 N/m: a 2 mm stretch pulls with ~10 N
    assert info["tether_force"] > 5.0


def test_cable_too_short_for_the_start_is_an_error():
    with pytest.raises(ValueError, match="tether.length"):
        gym.make("vortex_env:VortexPulse-v0", physics={"tether": {"length": 0.9}})


@pytest.mark.parametrize("scenario", ["paper-sawtooth-ceiling", "paper-pulse-floor"])
def test_paper_paths_end_with_small_twist(scenario):
    env = make_env(scenario)
    m, trace = rollout(env, PIDPolicy(env), 0)
    assert m["success"]
    assert abs(trace.array("tether_twist")[-1]) < math.pi / 2


def test_chain_stays_finite_through_a_paper_episode():
    env = make_env("paper-sawtooth-ceiling", tether="chain")
    m, trace = rollout(env, PIDPolicy(env), 0)
    force = trace.array("tether_force")
    assert np.all(np.isfinite(force)) and force.max() < 20.0
    assert m["success"] and m["max_cross_track_scan_mm"] < 4.0
