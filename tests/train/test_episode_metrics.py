"""train.evaluate.episode_metrics on a hand-made trace: every results.json metric by hand."""

import pytest

from train.evaluate import FORCE_SETTLE_S, Trace, episode_metrics

#: eight control steps, one column per step (times in s, lengths in m, forces in N)
TIME = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]
SCAN = [False, True, True, False, True, True, False, False]
CROSS = [0.010, 0.001, 0.005, 0.050, 0.005, 0.007, 0.002, 0.020]
TRACK = [0.012, 0.003, 0.006, 0.060, 0.004, 0.009, 0.001, 0.030]
HEADING = [0.5, -0.08, 0.02, 1.2, 0.05, -0.01, 0.3, 0.0]
SPEED = [0.15, -0.06, 0.05, 0.15, 0.07, 0.06, 0.0, 0.1]  # backwards on the first scan step
FORCE = [20.0, 30.0, 35.0, 36.0, 44.0, 37.0, 34.5, 36.5]
FORCE_REF = [36.0] * 8
THROTTLE = [0.66, 0.60, 0.60, 0.64, 0.72, 0.64, 0.60, 0.66]
TWIST = [0.0, 0.1, -0.4, 0.2, 0.0, 0.0, 0.0, 0.0]
TETHER = [0.3, 0.5, 0.2, 0.1, 0.0, 0.0, 0.0, 0.4]


def _trace(scan=SCAN):
    trace = Trace()
    for k, t in enumerate(TIME):
        trace.add({"time": t, "position": (0.1 * k, 0.0), "yaw": 0.0, "reference": (0.1 * k, 0.01),
                   "heading_error": HEADING[k], "speed": SPEED[k], "v_ref": 0.06,
                   "scan": scan[k], "adhesion_force": FORCE[k], "adhesion_ref": FORCE_REF[k],
                   "throttle": THROTTLE[k], "cross_track_error": CROSS[k],
                   "tracking_error": TRACK[k], "tether_force": TETHER[k],
                   "tether_twist": TWIST[k]})
    return trace


INFO = {"coverage": 0.75, "energy": 123.5}


def test_metrics_of_a_completed_episode_by_hand():
    m = episode_metrics(_trace(), INFO, "completed", False, 4.25)
    assert m["success"] is True and m["termination_reason"] == "completed"
    assert m["completion_time_s"] == 8.0 and m["episode_time_s"] == 8.0 and m["steps"] == 8
    # scan steps 2, 3, 5, 6: cross-track 1, 5, 5, 7 mm -> max 7 mm (the 50 mm off scan is not
    # counted), rms sqrt((1 + 25 + 25 + 49) / 4) = sqrt(25) = 5 mm
    assert m["max_cross_track_scan_mm"] == pytest.approx(7.0, abs=1e-9)
    assert m["rms_cross_track_scan_mm"] == pytest.approx(5.0, abs=1e-9)
    assert m["max_cross_track_mm"] == pytest.approx(50.0, abs=1e-9)  # over the whole episode
    assert m["max_tracking_error_mm"] == pytest.approx(60.0, abs=1e-9)
    # tracking error on scan steps 2, 3, 5, 6: 3, 6, 4, 9 mm -> 9 mm (the paper's figure)
    assert m["max_tracking_error_scan_mm"] == pytest.approx(9.0, abs=1e-9)
    # |heading| on scan: 0.08, 0.02, 0.05, 0.01 -> 0.08 rad (not the 1.2 rad off scan)
    assert m["max_abs_heading_scan_rad"] == pytest.approx(0.08, abs=1e-12)
    # |speed| on scan: (0.06 + 0.05 + 0.07 + 0.06) / 4 = 0.06 m/s (backwards counts as speed)
    assert m["mean_speed_scan_mps"] == pytest.approx(0.06, abs=1e-12)
    # force error after the first 5 s only (t > 5: steps 6, 7, 8): |37 - 36|, |34.5 - 36|,
    # |36.5 - 36| = 1, 1.5, 0.5 -> max 1.5 N; the 16 N at 1 s and the 8 N at t = 5 s are out
    assert FORCE_SETTLE_S == 5.0
    assert m["max_abs_force_error_N"] == pytest.approx(1.5, abs=1e-12)
    # 95th percentile of (0.5, 1, 1.5), linear interpolation: 1 + 0.9 * 0.5 = 1.45 N
    assert m["p95_abs_force_error_N"] == pytest.approx(1.45, abs=1e-12)
    assert m["mean_adhesion_ref_N"] == pytest.approx(36.0, abs=1e-12)
    # throttle: sum 5.12 over 8 steps = 0.64, peak 0.72 (at 5 s); the first peak is looked for
    # in the first 2 s: max(0.66, 0.60) = 0.66
    assert m["mean_throttle"] == pytest.approx(0.64, abs=1e-12)
    assert m["peak_throttle"] == pytest.approx(0.72, abs=1e-12)
    assert m["first_peak_throttle"] == pytest.approx(0.66, abs=1e-12)
    assert m["max_abs_tether_twist_rad"] == pytest.approx(0.4, abs=1e-12)
    assert m["max_tether_force_N"] == pytest.approx(0.5, abs=1e-12)
    assert (m["coverage"], m["energy_J"], m["return"]) == (0.75, 123.5, 4.25)


def test_metrics_of_a_failed_episode():
    m = episode_metrics(_trace(), INFO, "lost_path", False, -3.0)
    assert m["success"] is False and m["termination_reason"] == "lost_path"
    assert m["completion_time_s"] is None and m["episode_time_s"] == 8.0


def test_metrics_of_a_truncated_episode():
    m = episode_metrics(_trace(), INFO, None, True, 0.0)
    assert m["success"] is False and m["termination_reason"] == "truncated"
    assert m["completion_time_s"] is None


def test_scan_metrics_are_none_without_scan_steps():
    m = episode_metrics(_trace(scan=[False] * 8), INFO, "detached", False, 0.0)
    for key in ("max_cross_track_scan_mm", "rms_cross_track_scan_mm",
                "max_abs_heading_scan_rad", "mean_speed_scan_mps", "max_tracking_error_scan_mm"):
        assert m[key] is None, key
    assert m["max_cross_track_mm"] == pytest.approx(50.0, abs=1e-9)


def test_a_trace_shorter_than_the_settling_time_uses_all_its_force_errors():
    trace = Trace()
    for k, t in enumerate(TIME[:3]):  # t <= 3 s < 5 s: nothing has settled
        trace.add({"time": t, "position": (0.0, 0.0), "yaw": 0.0, "reference": (0.0, 0.0),
                   "heading_error": 0.0, "speed": 0.0, "v_ref": 0.0, "scan": False,
                   "adhesion_force": FORCE[k], "adhesion_ref": 36.0, "throttle": 0.5,
                   "cross_track_error": 0.0, "tracking_error": 0.0, "tether_force": 0.0,
                   "tether_twist": 0.0})
    m = episode_metrics(trace, INFO, None, True, 0.0)
    # |20 - 36|, |30 - 36|, |35 - 36| = 16, 6, 1 -> 16 N
    assert m["max_abs_force_error_N"] == pytest.approx(16.0, abs=1e-12)
    # 95th percentile of (1, 6, 16): 6 + 0.9 * (16 - 6) = 15 N
    assert m["p95_abs_force_error_N"] == pytest.approx(15.0, abs=1e-12)


def test_wheel_metrics_by_hand():
    # lifted wheels per step 0, 1, 1, 2, 0, 1, 0, 0: three wheels (exactly one lifted) on 3 of
    # 8 steps = 0.375, any lifted on 4 of 8 = 0.5; wheels sliding 0, 4, 2, 0, 0, 0, 1, 1: a
    # mean of 1 wheel of 4 = 0.25
    lifted = [0, 1, 1, 2, 0, 1, 0, 0]
    sliding = [0, 4, 2, 0, 0, 0, 1, 1]
    trace = Trace()
    for k, t in enumerate(TIME):
        trace.add({"time": t, "position": (0.1 * k, 0.0), "yaw": 0.0, "reference": (0.1 * k, 0.01),
                   "heading_error": 0.0, "speed": 0.06, "v_ref": 0.06, "scan": SCAN[k],
                   "adhesion_force": 36.0, "adhesion_ref": 36.0, "throttle": 0.6,
                   "cross_track_error": 0.0, "tracking_error": 0.0, "tether_force": 0.0,
                   "tether_twist": 0.0, "wheels_lifted": lifted[k], "wheels_sliding": sliding[k]})
    m = episode_metrics(trace, INFO, "completed", False, 0.0)
    assert m["three_wheel_fraction"] == pytest.approx(0.375, abs=1e-12)
    assert m["wheel_lift_fraction"] == pytest.approx(0.5, abs=1e-12)
    assert m["sliding_wheel_fraction"] == pytest.approx(0.25, abs=1e-12)


def test_a_trace_without_wheel_counts_has_four_wheels_down_none_sliding():
    m = episode_metrics(_trace(), INFO, "completed", False, 0.0)  # made by hand: no counts
    assert m["three_wheel_fraction"] == m["wheel_lift_fraction"] == 0.0
    assert m["sliding_wheel_fraction"] == 0.0


def test_return_by_term_adds_up_to_the_return():
    """Each term's share of the return: the shares add up to the return; on a completed path
    the completion share is its weight (20 x 1), the terminal share 0, the coverage share 20 x
    the coverage and the progress share 5 x 1 (p_ref went the whole way), the alignment share 0
    (its default weight)."""
    from baselines import PIDPolicy
    from train.evaluate import make_env, rollout

    env = make_env("paper-sawtooth-ceiling", area_length=0.05)
    m, _ = rollout(env, PIDPolicy(env), 0)
    assert m["success"]
    shares = {k: v for k, v in m.items() if k.startswith("return_")}
    assert len(shares) == 11
    assert sum(shares.values()) == pytest.approx(m["return"], rel=1e-9)
    assert m["return_completion"] == 20.0
    assert m["return_terminal"] == 0.0 and m["return_alignment"] == 0.0
    assert m["return_coverage"] == pytest.approx(20.0 * m["coverage"], rel=1e-6)
    assert m["return_progress"] == pytest.approx(5.0, rel=1e-6)
    assert m["return_tracking"] > 0 > m["return_cross_track"]


def test_return_by_term_unknown_without_rewards():
    m = episode_metrics(_trace(), INFO, "completed", False, 4.25)
    assert m["return"] == 4.25 and m["return_tracking"] is None
