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
    # the paper's tracking error (< 4 mm), two-sided: p_ref is followed lag_set = 4.5 mm behind,
    # less the 20 ms latency's 1.2 mm (0.06 m/s), so the error is ~3.3 mm, not ~0
    assert 1.0 <= m["max_tracking_error_scan_mm"] < 4.0
    assert m["max_cross_track_scan_mm"] < 4.0
    assert m["max_abs_heading_scan_rad"] <= 0.1
    # m g (K + 1) = 2.21 * 9.81 * 1.66 = 35.99 N, plus the measured tilt's bias: per IMU axis
    # sqrt(0.002^2 + (0.65 * 0.01)^2) = 0.0068 rad of noise and vibration at 65 % throttle, whose
    # radial mean sqrt(pi / 2) 0.0068 = 0.0085 rad enters Eq. 1's sqrt term: (m g / mu) 0.0085
    # (K + 1) = 36.13 * 0.0085 * 1.66 = 0.51 N: 36.50 N
    assert m["mean_adhesion_ref_N"] == pytest.approx(36.50, abs=0.1)
    f, fr, t = trace.array("adhesion_force"), trace.array("adhesion_ref"), trace.array("time")
    assert np.mean(np.abs(f - fr)[t > 5.0] <= 1.2) >= 0.95
    # T = (F / F_max)^(1/1.5) = (36.50 / 70)^(2/3) = 0.6478
    assert m["mean_throttle"] == pytest.approx(0.6478, abs=0.005)
    # the fan spun up from rest while the robot is held: the PI's overshoot, Fig. 7's ~70 %
    assert m["first_peak_throttle"] == pytest.approx(0.70, abs=0.03)


@pytest.mark.parametrize("seed", SEEDS)
def test_sawtooth_returns_run_backwards_and_tracking_error_is_the_lag(seed):
    """Eq. 5: the returns are driven backwards (no U-turn: the yaw stays near 0). The tracking
    error on scan is the lag: ``lag_set`` = 4.5 mm measured on the 20 ms late position, i.e.
    4.5 - 1.2 = 3.3 mm true, within the noise."""
    from baselines.tuned import TUNED

    m, trace = _run("paper-sawtooth-ceiling", seed, area_length=0.3)
    back = np.diff(trace.array("ref_x")) < -1e-5  # p_ref moving in -x: the returns
    assert back.sum() > 500
    assert np.mean(trace.array("speed")[1:][back] < 0.0) > 0.95
    assert np.abs(trace.array("tether_twist")).max() < 0.2  # yaw - yaw0 [rad]
    lag = 1000 * TUNED.floor_gains.lag_set  # [mm]; the ceiling runs on the floor/ceiling gains
    late = 1000 * 0.02 * 0.06  # the motion capture's 20 ms latency at 0.06 m/s [mm]
    # the maximum over a run's ~1,000 scan steps sits above the mean lag by the lag control's
    # noise (0.3 mm position noise per axis, differenced and filtered): within 0.8 mm
    assert lag - late <= m["max_tracking_error_scan_mm"] <= lag - late + 0.8


def test_integral_los_removes_the_steady_offset_plain_los_keeps():
    """Seed 2's world (its servo gain mismatch and friction field) holds the robot 0.2-0.4 mm off
    the line under plain LOS: a P heading loop needs a standing aim angle, which LOS makes
    ``los_lookahead`` times it in cross-track. The cross-track integral (``los_ki``) takes it
    out: the RMS on scan falls by more than half (0.24 to 0.06 mm measured)."""
    from dataclasses import replace

    from baselines.tuned import TUNED

    rms = {}
    for ki in (0.0, TUNED.floor_gains.los_ki):
        cfg = replace(TUNED, floor_gains=replace(TUNED.floor_gains, los_ki=ki))
        env = make_env("paper-sawtooth-ceiling", area_length=0.3)
        m, _ = rollout(env, PIDPolicy(env, config=cfg), 2)
        assert m["success"]
        rms[ki] = m["rms_cross_track_scan_mm"]
    assert TUNED.floor_gains.los_ki > 0.0
    assert rms[TUNED.floor_gains.los_ki] < 0.5 * rms[0.0]


@pytest.mark.parametrize("seed", SEEDS)
def test_pulse_floor_meets_the_paper(seed):
    m, trace = _run("paper-pulse-floor", seed, area_length=1.0, area_width=0.6)  # 2 lines
    assert m["success"]
    assert trace.array("speed").min() > -0.01  # the 90 deg corners are never reversed into
    assert m["max_cross_track_scan_mm"] <= 6.0
    assert 1.0 <= m["max_tracking_error_scan_mm"] <= 6.0  # Fig. 8: 6 mm
    assert m["mean_speed_scan_mps"] == pytest.approx(0.06, abs=0.005)
    assert m["max_abs_heading_scan_rad"] <= 0.1


@pytest.mark.parametrize("inclination", [45.0, 90.0, 135.0])
def test_wall_sawtooth_horizontal_lines(inclination):
    """With the default K (``physics.adhesion.compensator_gain``): at 45 deg the paper's
    K = 0.66 would leave sliding friction 0.82 N above gravity's in-plane pull (2 % of mu_k N),
    which the calibrated world's 3 % friction field takes (seeds 0-19: 9 of 20 complete,
    docs/REPRODUCTION.md); the default raises K to 0.80 there (1.52 N: 3 standard deviations),
    and keeps 0.66 at 90 and 135 deg."""
    m, _ = _run("wall-sawtooth", 0, area_length=0.3, inclination_deg=inclination)
    assert m["success"], m["termination_reason"]
    # SPEC §6 held <= 4 mm on a vertical wall; creep adds a steady offset: the slip angle
    # m g / (C N) = 21.68 / (20 * 60) = 0.018 rad is steered out over the 0.1 m look-ahead
    # only 1.8 mm off the line
    assert m["max_cross_track_scan_mm"] <= 5.0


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
