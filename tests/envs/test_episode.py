"""The env's per-step bookkeeping (``vortex_env.envs.episode``): the heading error after the
direction filter, and the termination checks, against hand-worked values."""

import math

import gymnasium as gym
import numpy as np
import pytest

from vortex_env.envs.episode import heading_error


def test_heading_error_after_the_direction_filter():
    """SPEC §6, Eq. 3-5: e = wrap(atan2(y_ref - y, x_ref - x) - yaw); if |e| > pi/2 the robot
    drives backwards and the heading feedback is shifted by pi, so e ends in [-pi/2, pi/2]."""
    # p_ref ahead and to the left: atan2(1, 0.1) = pi/2 - atan(0.1) = 1.570796 - 0.099669
    assert heading_error(0, 0, 0, 0.1, 1, 1) == pytest.approx(1.471128, abs=1e-6)
    # p_ref behind, a little left: atan2(0.1, -1) = pi - atan(0.1) = 3.041924 > pi/2, so
    # backwards: 3.041924 - pi = -0.099669 (reversing, the robot's rear must turn right)
    assert heading_error(0, 0, 0, -1, 0.1, 1) == pytest.approx(-0.099669, abs=1e-6)
    # behind, a little right: atan2(-0.1, -1) = -3.041924, shifted by +pi: +0.099669
    assert heading_error(0, 0, 0, -1, -0.1, 1) == pytest.approx(0.099669, abs=1e-6)
    # straight ahead / straight behind: 0 either way
    assert heading_error(0, 0, 0, 1, 0, 1) == pytest.approx(0.0, abs=1e-12)
    assert heading_error(0, 0, 0, -1, 0, 1) == pytest.approx(0.0, abs=1e-12)
    # relative to the robot's pose: at (1, 1) facing +y (yaw pi/2), p_ref (1, 2) is ahead
    assert heading_error(1, 1, math.pi / 2, 1, 2, 1) == pytest.approx(0.0, abs=1e-12)
    # at yaw pi/2, p_ref at +x: atan2(0, 1) - pi/2 = -pi/2, not beyond pi/2: kept
    assert heading_error(0, 0, math.pi / 2, 1, 0, 1) == pytest.approx(-math.pi / 2, abs=1e-12)
    # a yaw of many turns wraps: yaw 4 pi + 0.3, p_ref ahead on +x: e = -0.3
    assert heading_error(0, 0, 4 * math.pi + 0.3, 1, 0, 1) == pytest.approx(-0.3, abs=1e-9)
    # on p_ref the bearing is undefined: 0
    assert heading_error(0.2, 0.1, 1.0, 0.2, 0.1, 0.0) == 0.0


def _filtered(x, y, yaw, rx, ry):
    """Eq. 3-5 written out again for the rollout check."""
    e = math.atan2(ry - y, rx - x) - yaw
    e = math.atan2(math.sin(e), math.cos(e))  # wrapped to [-pi, pi]
    if abs(e) > math.pi / 2:
        e -= math.copysign(math.pi, e)
    return e


def _check_rollout(env, actions):
    """Every step's info["heading_error"] in [-pi/2, pi/2] and equal to Eq. 3-5 of its own
    position, yaw and reference; returns how often the filter turned it (|raw e| > pi/2)."""
    flipped = 0
    for a in actions:
        _, _, term, trunc, info = env.step(a)
        e = info["heading_error"]
        assert -math.pi / 2 <= e <= math.pi / 2, e
        if info["tracking_error"] > 1e-6:
            x, y = info["position"]
            rx, ry = info["reference"]
            assert e == pytest.approx(_filtered(x, y, info["yaw"], rx, ry), abs=1e-9)
            raw = math.atan2(ry - y, rx - x) - info["yaw"]
            flipped += abs(math.atan2(math.sin(raw), math.cos(raw))) > math.pi / 2
        if term or trunc:
            env.reset()
    return flipped


@pytest.mark.parametrize("scenario", ["wall-sawtooth", "paper-sawtooth-ceiling"])
def test_info_heading_error_stays_in_half_pi_over_a_random_rollout(scenario):
    env = gym.make("vortex_env:VortexSawtooth-v0", scenario=scenario)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    _check_rollout(env, rng.uniform(-1, 1, (1500, 2)).astype(np.float32))


def test_info_heading_error_folds_while_spinning():
    # floor, time reference: p_ref runs ahead at 0.06 m/s while the robot spins on the spot,
    # so the bearing to p_ref sweeps every angle relative to the heading, beyond pi/2 too
    env = gym.make("vortex_env:VortexPulse-v0", noise=False, tether="none")
    env.reset(seed=0)
    spin = np.tile(np.array([-0.8, 0.8], dtype=np.float32), (240, 1))  # 4.8 s
    assert _check_rollout(env, spin) > 20  # the direction filter did fold e


def test_reversing_off_the_floor_panel_is_off_surface():
    """paper-pulse-floor: waypoints span x in [-0.25, 2.25], y in [0.15, 0.75]; the panel is
    that box grown by panel_margin 0.6 m, so its left edge is x0 = -0.25 - 0.6 = -0.85.
    The robot starts at A1' (-0.25, 0.15) facing +x and reverses at full speed, 0.18 m/s
    behind a first-order servo (tau 0.03 s): x(t) = -0.25 - 0.18 (t - 0.03) once settled,
    so it crosses -0.85 at t = 0.6 / 0.18 + 0.03 = 3.363 s, in the 169th control step
    (3.36 s: 0.5994 m travelled; 3.38 s: 0.603 m). Straight driving on the floor has no slip.
    lost_distance 10 m keeps "lost_path" out of the way (p_ref runs on along +x); no cable."""
    env = gym.make("vortex_env:VortexPulse-v0", fidelity="ideal", noise=False, tether="none",
                   task={"lost_distance": 10})
    _, info = env.reset(seed=0)
    assert env.unwrapped.panel[0] == pytest.approx(-0.85, abs=1e-12)
    np.testing.assert_allclose(info["position"], (-0.25, 0.15), atol=1e-12)
    steps = 0
    for _ in range(400):
        _, reward, term, trunc, info = env.step(np.array([-1.0, -1.0], dtype=np.float32))
        steps += 1
        if term or trunc:
            break
    assert term and info["termination_reason"] == "off_surface"
    assert steps == 169
    x, y = info["position"]
    # just past the edge: less than one control step's travel, 0.18 * 0.02 = 3.6 mm
    assert -0.85 - 0.0036 < x < -0.85
    assert y == pytest.approx(0.15, abs=1e-4)  # straight back along the line
    assert info["rewards"]["terminal"] == -1.0
