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
    from vortex_env.envs.reward import weighted_sum

    cfg = env.unwrapped.reward_cfg
    assert r == weighted_sum(info["rewards"], cfg)
    assert r == sum(getattr(cfg, k) * v for k, v in info["rewards"].items())
    assert O.SIZE == env.observation_space.shape[0]


def test_progress_reference_waits_for_the_robot():
    env = gym.make("vortex_env:VortexSawtooth-v0", reference="progress", noise=False)
    env.reset(seed=0)
    for _ in range(200):
        env.step(np.zeros(2, dtype=np.float32))
    task = env.unwrapped.task
    pause = int(round(1.0 / 0.02))  # the 1 s pause at A1'' is held for its duration
    # standing still, p_ref only runs ahead to the reach radius (2 cm at 1.2 mm per point)
    assert pause <= task.idx <= pause + int(0.02 / (0.06 * 0.02)) + 2
    timed = gym.make("vortex_env:VortexSawtooth-v0", noise=False)
    timed.reset(seed=0)
    for _ in range(200):
        timed.step(np.zeros(2, dtype=np.float32))
    assert timed.unwrapped.task.idx == 200


def test_cross_track_term_and_segment_direction():
    """cross_track = -min(ct / scale, 1) on scan segments, 0 elsewhere; obs 26-27 is the unit
    vector of the segment heading (entry 9) in the body frame."""
    env = gym.make("vortex_env:VortexSawtooth-v0", reward={"cross_track_scale": 0.002})
    obs, _ = env.reset(seed=3)
    seen_scan = seen_other = saturated = False
    for _ in range(2500):
        # veer left of the line: the cross-track error grows past the 2 mm scale
        obs, _, term, trunc, info = env.step(np.array([0.30, 0.34], dtype=np.float32))
        term_ct = info["rewards"]["cross_track"]
        if info["scan"]:
            seen_scan = True
            expected = -min(info["cross_track_error"] / 0.002, 1.0)
            assert term_ct == expected
            saturated |= term_ct == -1.0
        else:
            seen_other = True
            assert term_ct == 0.0
        angle = float(obs[O.SEGMENT_HEADING])
        np.testing.assert_allclose(obs[O.SEGMENT_DIR], [math.cos(angle), math.sin(angle)],
                                   atol=1e-6)
        if term or trunc:
            break
    assert seen_scan and seen_other and saturated


def test_reward_terms_stay_finite_on_non_finite_errors():
    from vortex_env.config import RewardConfig
    from vortex_env.envs.reward import step_reward

    reward, terms = step_reward(math.nan, math.nan, math.nan, True, 0.0, 0.0, [0.0, 0.0],
                                [0.0, 0.0], 0.5, 1.5, "numerical", RewardConfig())
    # a numerical end: every error term at its worst value, not NaN
    assert (terms["tracking"], terms["heading"], terms["cross_track"]) == (0.0, -1.0, -1.0)
    assert math.isfinite(reward)
