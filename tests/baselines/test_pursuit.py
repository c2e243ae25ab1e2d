"""baselines.PursuitPolicy: the action law by hand, validation, and the hard case it completes."""

import math

import gymnasium as gym
import numpy as np
import pytest

from baselines import PursuitConfig, PursuitPolicy, pursuit_action
from vortex_env.envs import observation as O


def _obs_with_lookahead(bx: float, by: float, k: int = 1) -> np.ndarray:
    obs = np.zeros(O.SIZE, dtype=np.float32)
    obs[O.LOOKAHEAD.start + 2 * k] = bx
    obs[O.LOOKAHEAD.start + 2 * k + 1] = by
    return obs


def test_action_law_by_hand():
    cfg = PursuitConfig()  # look-ahead 1, threshold 0.5 rad, speed gain 20 /m, steer 0.5 /rad
    # point 2 cm ahead, 0.2 rad to the left: v = min(1, 20 * 0.02) = 0.4, steer 0.5 * 0.2 = 0.1
    d = 0.02
    left, right = pursuit_action(_obs_with_lookahead(d * math.cos(0.2), d * math.sin(0.2)), cfg)
    assert (left, right) == pytest.approx((0.3, 0.5), abs=1e-6)
    # far ahead: full speed, clipped to 1 on the outer wheel
    left, right = pursuit_action(_obs_with_lookahead(1.0, 0.1), cfg)
    e = math.atan2(0.1, 1.0)
    assert (left, right) == pytest.approx((1.0 - 0.5 * e, 1.0), abs=1e-6)
    # behind on the right (heading error -2 rad > threshold): spin clockwise at full speed
    assert pursuit_action(_obs_with_lookahead(math.cos(-2.0), math.sin(-2.0)), cfg) == (1.0, -1.0)
    # the other look-ahead entries are not read
    assert pursuit_action(_obs_with_lookahead(1.0, 0.0, k=2), cfg) == (0.0, 0.0)


def test_config_is_validated():
    for bad in ({"lookahead": 3}, {"turn_speed": 1.5}, {"throttle": -0.1}, {"lookahead": 1.0},
                {"speed_gain": float("nan")}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            PursuitConfig(**bad)
    assert PursuitConfig(throttle=np.float32(0.5)).throttle == 0.5  # a numpy scalar is a number


def test_predict_batches_and_owns_the_throttle_with_agent_adhesion():
    env = gym.make("vortex_env:VortexPulse-v0", scenario="wall-pulse", adhesion="agent")
    obs, _ = env.reset(seed=0)
    policy = PursuitPolicy(env)
    one, _ = policy.predict(obs)
    many, _ = policy.predict(np.stack([obs, obs]))
    assert one.shape == (3,) and many.shape == (2, 3) and np.array_equal(many[1], one)
    assert one[2] == 1.0  # throttle 1 -> action 2 * 1 - 1
    assert PursuitPolicy(gym.make("vortex_env:VortexPulse-v0")).predict(obs)[0].shape == (2,)


@pytest.mark.parametrize("env_id, kwargs", [
    ("vortex_env:VortexPulse-v0", {"scenario": "wall-pulse"}),  # adhesion="auto"
    ("vortex_env:VortexSawtooth-v0", {"scenario": "wall-sawtooth", "area_yaw_deg": 90.0}),
])
def test_it_completes_the_wall_cases_the_pid_does_not(env_id, kwargs):
    env = gym.make(env_id, **kwargs)
    obs, _ = env.reset(seed=0)
    policy = PursuitPolicy(env)
    while True:
        obs, _, term, trunc, info = env.step(policy.predict(obs)[0])
        if term or trunc:
            break
    assert info["termination_reason"] == "completed"
    assert info["coverage"] > 0.94  # 114/120 cells on the vertical lines: it starts them late


def test_pid_pursuit_takes_the_pids_action_on_scan_and_pursuits_elsewhere():
    from baselines import PIDPolicy, PIDPursuitPolicy

    env = gym.make("vortex_env:VortexPulse-v0", scenario="wall-pulse")
    obs, _ = env.reset(seed=0)
    hybrid, pid, pursuit = PIDPursuitPolicy(env), PIDPolicy(env), PursuitPolicy(env)
    n_scan = n_corner = 0
    for _ in range(1500):  # past the end of the first line (~21 s) into the corner
        a, _ = hybrid.predict(obs)
        b, _ = pid.predict(obs)  # a second PID fed the same observations: the same state
        c, _ = pursuit.predict(obs)
        if obs[O.IS_SCAN] > 0.5:
            assert np.array_equal(a, b)
            n_scan += 1
        else:
            assert np.array_equal(a, c)
            n_corner += 1
        obs, _, term, trunc, _ = env.step(a)
        if term or trunc:
            break
    assert n_scan > 100 and n_corner > 100
