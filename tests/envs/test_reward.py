"""A policy that follows the path must score clearly better than one that ignores it."""

import math

import gymnasium as gym
import numpy as np
import pytest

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
    env = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal")
    env.reset(seed=0)
    _, r, _, _, info = env.step(np.array([0.2, 0.2], dtype=np.float32))
    from vortex_env.envs.reward import weighted_sum

    cfg = env.unwrapped.reward_cfg
    assert r == weighted_sum(info["rewards"], cfg)
    assert r == sum(getattr(cfg, k) * v for k, v in info["rewards"].items())
    # the terms are those of this step's info, by the formulas of reward.py:
    t = info["rewards"]
    assert t["tracking"] == pytest.approx(1.0 - min(info["tracking_error"] / 0.05, 1.0))
    # -(EDF power / max power) = -(F / F_max)^1.5 = -(T^1.5)^1.5 = -T^2.25 (momentum theory)
    assert t["energy"] == pytest.approx(-info["throttle"] ** 2.25)
    assert t["effort"] == pytest.approx(-0.04)  # -(0.2^2 + 0.2^2) / 2
    assert t["smoothness"] == pytest.approx(-0.04)  # previous action 0 after the reset
    assert info["segment"] == "pause" and not info["scan"]  # the 1 s pause at A1''
    assert (t["heading"], t["cross_track"]) == (0.0, 0.0)  # not on a scan segment
    assert O.SIZE == env.observation_space.shape[0]


def test_progress_reference_waits_for_the_robot():
    env = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal", reference="progress",
                   noise=False)
    env.reset(seed=0)
    for _ in range(200):
        env.step(np.zeros(2, dtype=np.float32))
    task = env.unwrapped.task
    pause = int(round(1.0 / 0.02))  # the 1 s pause at A1'' is held for its duration
    # standing still, p_ref only runs ahead to the reach radius (2 cm at 1.2 mm per point)
    assert pause <= task.idx <= pause + int(0.02 / (0.06 * 0.02)) + 2
    timed = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal", noise=False)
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


def test_step_reward_hand_values():
    """Each term and the weighted sum against the formulas of ``reward.py``'s table, worked by
    hand with the ``RewardConfig`` defaults (tracking 1, tracking_scale 0.05 m, heading 0.3,
    cross_track 0.5, cross_track_scale 0.01 m, coverage 20, progress 5, effort 0.01,
    smoothness 0.05, energy 0.02, terminal 50, completion 20)."""
    from vortex_env.config import RewardConfig
    from vortex_env.envs.reward import step_reward

    cfg = RewardConfig()
    args = (0.01, 0.3, 0.004, True, 0.0, 0.0, [0.5, -0.5], [0.0, 0.0], 0.64, 1.5)
    reward, t = step_reward(*args, None, cfg)
    assert t["tracking"] == pytest.approx(0.8)  # 1 - 0.01 / 0.05
    assert t["heading"] == pytest.approx(-0.190986, abs=1e-6)  # -0.3 / (pi / 2)
    assert t["cross_track"] == pytest.approx(-0.4)  # -0.004 / 0.01
    assert t["effort"] == pytest.approx(-0.25)  # -(0.5^2 + 0.5^2) / 2
    assert t["smoothness"] == pytest.approx(-0.25)  # -((0.5 - 0)^2 + (-0.5 - 0)^2) / 2
    assert t["energy"] == pytest.approx(-0.512)  # -(0.64^1.5) = -(0.8^3)
    assert (t["coverage"], t["progress"], t["terminal"], t["completion"]) == (0, 0, 0, 0)
    # 1 * 0.8 + 0.3 * (-0.190986) + 0.5 * (-0.4) + 0.01 * (-0.25) + 0.05 * (-0.25)
    #   + 0.02 * (-0.512) = 0.8 - 0.0572958 - 0.2 - 0.0025 - 0.0125 - 0.01024 = 0.5174642
    assert reward == pytest.approx(0.517464, abs=1e-6)

    # gains: + 20 * 0.01 coverage + 5 * 0.002 progress = + 0.2 + 0.01
    r_gain, t_gain = step_reward(0.01, 0.3, 0.004, True, 0.01, 0.002, [0.5, -0.5], [0.0, 0.0],
                                 0.64, 1.5, None, cfg)
    assert (t_gain["coverage"], t_gain["progress"]) == (0.01, 0.002)
    assert r_gain == pytest.approx(0.517464 + 0.21, abs=1e-6)

    # completed: completion +1 (weight 20), terminal 0
    r_done, t_done = step_reward(*args, "completed", cfg)
    assert (t_done["completion"], t_done["terminal"]) == (1.0, 0.0)
    assert r_done == pytest.approx(0.517464 + 20.0, abs=1e-6)
    # a failure: terminal -1 (weight 50), completion 0
    for reason in ("detached", "off_surface", "lost_path", "tether_overstretch",
                   "tether_twist"):
        r_fail, t_fail = step_reward(*args, reason, cfg)
        assert (t_fail["completion"], t_fail["terminal"]) == (0.0, -1.0), reason
        assert r_fail == pytest.approx(0.517464 - 50.0, abs=1e-6), reason
    # truncation is not a failure: the env passes reason None (no terminal term)

    # off a scan segment: no heading or cross-track term
    # 0.8 - 0.0025 - 0.0125 - 0.01024 = 0.77476
    r_off, t_off = step_reward(0.01, 0.3, 0.004, False, 0.0, 0.0, [0.5, -0.5], [0.0, 0.0],
                               0.64, 1.5, None, cfg)
    assert (t_off["heading"], t_off["cross_track"]) == (0.0, 0.0)
    assert r_off == pytest.approx(0.77476, abs=1e-6)

    # saturation: tracking error 0.1 m > 0.05 m -> 0; heading 2 rad > pi/2 -> -1;
    # cross-track 0.03 m > 0.01 m -> -1
    _, t_sat = step_reward(0.1, 2.0, 0.03, True, 0.0, 0.0, [0.0, 0.0], [0.0, 0.0], 0.0, 1.5,
                           None, cfg)
    assert (t_sat["tracking"], t_sat["heading"], t_sat["cross_track"]) == (0.0, -1.0, -1.0)
    assert (t_sat["effort"], t_sat["smoothness"], t_sat["energy"]) == (0.0, 0.0, 0.0)

    # three actions (adhesion="agent"): effort -(1 + 0 + 0.25) / 3, smoothness
    # -((1 - 0)^2 + (0 - 1)^2 + (0.5 - 0.5)^2) / 3
    _, t3 = step_reward(0.0, 0.0, 0.0, True, 0.0, 0.0, [1.0, 0.0, 0.5], [0.0, 1.0, 0.5], 0.0,
                        1.5, None, cfg)
    assert t3["effort"] == pytest.approx(-1.25 / 3)
    assert t3["smoothness"] == pytest.approx(-2.0 / 3)
