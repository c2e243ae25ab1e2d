"""The reference controller on the real physics, against the paper's figures (SPEC §7).

Shortened areas keep CI fast; every requirement is the one of the full experiment.
"""

import numpy as np
import pytest

from baselines import PIDPolicy
from train.evaluate import make_env, rollout

SEEDS = (0, 1)


def _run(scenario, seed, **kw):
    env = make_env(scenario, **kw)
    metrics, trace = rollout(env, PIDPolicy(env), seed)
    env.close()
    return metrics, trace


@pytest.mark.parametrize("seed", SEEDS)
def test_sawtooth_ceiling_meets_the_paper(seed):
    m, trace = _run("paper-sawtooth-ceiling", seed, area_length=0.3)
    assert m["success"]
    assert m["max_cross_track_scan_mm"] < 4.0
    assert m["max_abs_heading_scan_rad"] <= 0.1
    # m g (K + 1) = 2.21 * 9.81 * 1.66 = 35.99 N; the IMU's angle noise adds 0.15 N (Eq. 1's
    # sqrt term of a noisy tilt: tests/train/test_cli.py works it out)
    assert m["mean_adhesion_ref_N"] == pytest.approx(35.99, abs=0.3)
    f, fr, t = trace.array("adhesion_force"), trace.array("adhesion_ref"), trace.array("time")
    assert np.mean(np.abs(f - fr)[t > 5.0] <= 1.0) >= 0.95
    # T = (F / F_max)^(1/1.5) = (35.99 / 70)^(2/3) = 0.6418 (36.14 N: 0.6436)
    assert m["mean_throttle"] == pytest.approx(0.6418, abs=0.005)
    # The paper's first throttle overshoot (~70 %) is not reproduced: episodes start at the
    # steady state, so there is no start-up transient (docs/REPRODUCTION.md); the peak stays
    # within the noise of the mean.
    assert m["first_peak_throttle"] < 0.66


@pytest.mark.parametrize("seed", SEEDS)
def test_sawtooth_returns_run_backwards_and_tracking_error_is_the_lag(seed):
    """Eq. 5: the returns are driven backwards (no U-turn: the yaw stays near 0). The paper's
    tracking error (< 4 mm) is NOT reproduced, by design: the lag control keeps p_ref
    ``lag_set`` = 20 mm ahead (docs/REPRODUCTION.md), so the distance to p_ref is ~20 mm."""
    from baselines.tuned import TUNED

    m, trace = _run("paper-sawtooth-ceiling", seed, area_length=0.3)
    back = np.diff(trace.array("ref_x")) < -1e-5  # p_ref moving in -x: the returns
    assert back.sum() > 500
    assert np.mean(trace.array("speed")[1:][back] < 0.0) > 0.95
    assert np.abs(trace.array("tether_twist")).max() < 0.2  # yaw - yaw0 [rad]
    lag = 1000 * TUNED.floor_gains.lag_set  # [mm]; the ceiling runs on the floor/ceiling gains
    assert lag <= m["max_tracking_error_mm"] <= lag + 2.0


@pytest.mark.parametrize("seed", SEEDS)
def test_pulse_floor_meets_the_paper(seed):
    m, trace = _run("paper-pulse-floor", seed, area_length=1.0, area_width=0.6)  # 2 lines
    assert m["success"]
    assert trace.array("speed").min() > -0.01  # the 90 deg corners are never reversed into
    assert m["max_cross_track_scan_mm"] <= 6.0
    assert m["mean_speed_scan_mps"] == pytest.approx(0.06, abs=0.005)
    assert m["max_abs_heading_scan_rad"] <= 0.1


@pytest.mark.parametrize("inclination", [45.0, 90.0, 135.0])
def test_wall_sawtooth_horizontal_lines(inclination):
    m, _ = _run("wall-sawtooth", 0, area_length=0.3, inclination_deg=inclination)
    assert m["success"], m["termination_reason"]
    assert m["max_cross_track_scan_mm"] <= 4.0  # SPEC §6: <= 4 mm on a vertical wall


def test_literal_paper_loop_cuts_the_pulse_corners():
    """The paper's loop taken literally (tuned gains, every addition off: ``pid-paper``) steers
    straight at p_ref after an in-place corner turn; p_ref has run on along the next line, so
    the robot reaches it ~17-20 mm off the line: it completes, but misses the 6 mm bound that
    the shipped controller meets (docs/REPRODUCTION.md). It never drives backwards."""
    from train.policies import paper_loop_config

    env = make_env("paper-pulse-floor", area_length=1.0, area_width=0.6)
    m, trace = rollout(env, PIDPolicy(env, paper_loop_config()), 0)
    assert m["success"]
    assert m["max_cross_track_scan_mm"] > 10.0
    assert trace.array("speed").min() > -0.01
