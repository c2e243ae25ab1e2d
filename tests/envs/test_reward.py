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


@pytest.fixture(scope="module")
def first_step():
    """``(reward, info, reward config)`` of a step at the ideal sawtooth's start (the pause)."""
    env = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal")
    env.reset(seed=0)
    _, r, _, _, info = env.step(np.array([0.2, 0.2], dtype=np.float32))
    return r, info, env.unwrapped.reward_cfg


def test_reward_is_weighted_sum_of_terms(first_step):
    from vortex_env.envs.reward import weighted_sum

    r, info, cfg = first_step
    assert r == weighted_sum(info["rewards"], cfg)


def test_reward_is_the_plain_sum_of_weight_times_term(first_step):
    r, info, cfg = first_step
    assert r == sum(getattr(cfg, k) * v for k, v in info["rewards"].items())


def test_tracking_term_is_one_minus_the_scaled_tracking_error(first_step):
    _, info, _ = first_step
    assert info["rewards"]["tracking"] == pytest.approx(
        1.0 - min(info["tracking_error"] / 0.05, 1.0))


def test_energy_term_is_minus_the_throttle_to_the_power_2_25(first_step):
    # -(EDF power / max power) = -(F / F_max)^1.5 = -(T^1.5)^1.5 = -T^2.25 (momentum theory)
    _, info, _ = first_step
    assert info["rewards"]["energy"] == pytest.approx(-info["throttle"] ** 2.25)


def test_effort_term_of_the_first_step(first_step):
    t = first_step[1]["rewards"]
    assert t["effort"] == pytest.approx(-0.04)  # -(0.2^2 + 0.2^2) / 2


def test_smoothness_term_of_the_first_step(first_step):
    t = first_step[1]["rewards"]
    assert t["smoothness"] == pytest.approx(-0.04)  # previous action 0 after the reset


def test_heading_and_cross_track_terms_are_zero_in_a_pause(first_step):
    _, info, _ = first_step
    assert info["segment"] == "pause" and not info["scan"]  # the 1 s pause at A1''
    assert (info["rewards"]["heading"], info["rewards"]["cross_track"]) == (0.0, 0.0)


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


def _veer_left(steps: int = 2500):
    """``(obs, info)`` of each step of a robot veering left of the sawtooth's line (the
    cross-track error grows past a 2 mm scale)."""
    env = gym.make("vortex_env:VortexSawtooth-v0", reward={"cross_track_scale": 0.002})
    env.reset(seed=3)
    for _ in range(steps):
        obs, _, term, trunc, info = env.step(np.array([0.30, 0.34], dtype=np.float32))
        yield obs, info
        if term or trunc:
            break


def test_cross_track_term_is_the_scaled_error_on_scan_segments():
    """cross_track = -min(ct / scale, 1) on scan segments, reaching -1."""
    seen_scan = saturated = False
    for _, info in _veer_left():
        if info["scan"]:
            seen_scan = True
            term_ct = info["rewards"]["cross_track"]
            assert term_ct == -min(info["cross_track_error"] / 0.002, 1.0)
            saturated |= term_ct == -1.0
    assert seen_scan and saturated


def test_cross_track_term_is_zero_off_scan_segments():
    seen_other = False
    for _, info in _veer_left():
        if not info["scan"]:
            seen_other = True
            assert info["rewards"]["cross_track"] == 0.0
    assert seen_other


def test_segment_direction_is_the_unit_vector_of_the_segment_heading():
    """Observation entries 26-27 are (cos, sin) of entry 9, in the body frame."""
    for obs, _ in _veer_left(600):
        angle = float(obs[O.SEGMENT_HEADING])
        np.testing.assert_allclose(obs[O.SEGMENT_DIR], [math.cos(angle), math.sin(angle)],
                                   atol=1e-6)


# --------------------------------------------------------------------------- step_reward
#: the hand-worked case: tracking 0.01 m, heading 0.3 rad, cross-track 0.004 m, on a scan,
#: action (0.5, -0.5) after (0, 0), throttle 0.64, power exponent 1.5
HAND = dict(tracking_error=0.01, heading_error=0.3, cross_track_error=0.004, scan=True,
            action=[0.5, -0.5], prev_action=[0.0, 0.0], throttle=0.64)
#: its reward with the RewardConfig defaults (tracking 1, tracking_scale 0.05 m, heading 0.3,
#: cross_track 0.5, cross_track_scale 0.01 m, effort 0.01, smoothness 0.05, energy 0.02):
#: 1 * 0.8 + 0.3 * (-0.190986) + 0.5 * (-0.4) + 0.01 * (-0.25) + 0.05 * (-0.25)
#: + 0.02 * (-0.512) = 0.5174642
HAND_REWARD = 0.517464


def _reward(*, tracking_error=0.0, heading_error=0.0, cross_track_error=0.0, scan=True,
            coverage_gain=0.0, progress_gain=0.0, action=(0.0, 0.0), prev_action=(0.0, 0.0),
            throttle=0.0, reason=None, exponent=1.5, cfg=None):
    """``step_reward`` of a step with these values (the others do not enter the reward)."""
    from vortex_env.config import RewardConfig
    from vortex_env.envs.reward import step_reward
    from vortex_env.envs.step_state import StepState

    step = StepState((0.0,) * 6, 0.0, 0.0, tracking_error, heading_error, cross_track_error,
                     0.0, 1, 0.0, 0.0, throttle, scan, coverage_gain, progress_gain,
                     list(action), list(prev_action), reason)
    return step_reward(step, cfg if cfg is not None else RewardConfig(), exponent)


def test_reward_terms_stay_finite_on_non_finite_errors():
    reward, terms = _reward(tracking_error=math.nan, heading_error=math.nan,
                            cross_track_error=math.nan, throttle=0.5, reason="numerical")
    # a numerical end: every error term at its worst value, not NaN
    assert (terms["tracking"], terms["heading"], terms["cross_track"]) == (0.0, -1.0, -1.0)
    assert math.isfinite(reward)


def test_step_reward_terms_by_hand():
    _, t = _reward(**HAND)
    assert t["tracking"] == pytest.approx(0.8)  # 1 - 0.01 / 0.05
    assert t["heading"] == pytest.approx(-0.190986, abs=1e-6)  # -0.3 / (pi / 2)
    assert t["cross_track"] == pytest.approx(-0.4)  # -0.004 / 0.01
    assert t["effort"] == pytest.approx(-0.25)  # -(0.5^2 + 0.5^2) / 2
    assert t["smoothness"] == pytest.approx(-0.25)  # -((0.5 - 0)^2 + (-0.5 - 0)^2) / 2
    assert t["energy"] == pytest.approx(-0.512)  # -(0.64^1.5) = -(0.8^3)
    assert (t["coverage"], t["progress"], t["terminal"], t["completion"]) == (0, 0, 0, 0)


def test_step_reward_weighted_sum_by_hand():
    reward, _ = _reward(**HAND)
    assert reward == pytest.approx(HAND_REWARD, abs=1e-6)


def test_step_reward_coverage_and_progress_gains():
    # + 20 * 0.01 coverage + 5 * 0.002 progress = + 0.2 + 0.01
    reward, t = _reward(**HAND, coverage_gain=0.01, progress_gain=0.002)
    assert (t["coverage"], t["progress"]) == (0.01, 0.002)
    assert reward == pytest.approx(HAND_REWARD + 0.21, abs=1e-6)


def test_step_reward_completion():
    # completed: completion +1 (weight 20), terminal 0
    reward, t = _reward(**HAND, reason="completed")
    assert (t["completion"], t["terminal"]) == (1.0, 0.0)
    assert reward == pytest.approx(HAND_REWARD + 20.0, abs=1e-6)


@pytest.mark.parametrize("reason", ["detached", "off_surface", "lost_path",
                                    "tether_overstretch", "tether_twist"])
def test_step_reward_failure(reason):
    # a failure: terminal -1 (weight 50), completion 0; truncation is not one (reason None)
    reward, t = _reward(**HAND, reason=reason)
    assert (t["completion"], t["terminal"]) == (0.0, -1.0)
    assert reward == pytest.approx(HAND_REWARD - 50.0, abs=1e-6)


def test_step_reward_off_a_scan_has_no_heading_or_cross_track_term():
    # 0.8 - 0.0025 - 0.0125 - 0.01024 = 0.77476
    reward, t = _reward(**{**HAND, "scan": False})
    assert (t["heading"], t["cross_track"]) == (0.0, 0.0)
    assert reward == pytest.approx(0.77476, abs=1e-6)


def test_step_reward_error_terms_saturate():
    # tracking error 0.1 m > 0.05 m -> 0; heading 2 rad > pi/2 -> -1; cross-track 0.03 m
    # > 0.01 m -> -1
    _, t = _reward(tracking_error=0.1, heading_error=2.0, cross_track_error=0.03)
    assert (t["tracking"], t["heading"], t["cross_track"]) == (0.0, -1.0, -1.0)


def test_step_reward_at_rest_costs_no_effort_smoothness_or_energy():
    _, t = _reward(tracking_error=0.1, heading_error=2.0, cross_track_error=0.03)
    assert (t["effort"], t["smoothness"], t["energy"]) == (0.0, 0.0, 0.0)


def test_step_reward_with_three_actions():
    # adhesion="agent": effort -(1 + 0 + 0.25) / 3, smoothness
    # -((1 - 0)^2 + (0 - 1)^2 + (0.5 - 0.5)^2) / 3
    _, t = _reward(action=(1.0, 0.0, 0.5), prev_action=(0.0, 1.0, 0.5))
    assert t["effort"] == pytest.approx(-1.25 / 3)
    assert t["smoothness"] == pytest.approx(-2.0 / 3)


def test_step_reward_is_weighted_sum_of_its_terms():
    from vortex_env.config import RewardConfig
    from vortex_env.envs.reward import weighted_sum

    cfg = RewardConfig(coverage=3.0, terminal=7.0)
    reward, terms = _reward(**HAND, coverage_gain=0.01, reason="lost_path", cfg=cfg)
    assert reward == weighted_sum(terms, cfg)
