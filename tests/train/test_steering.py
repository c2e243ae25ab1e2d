"""train.experiments.steering: the spectrum's period and the longest scan stretch by hand, and
the turn probe against hand-worked driving (straight: forward x max wheel speed x time)."""

import math

import numpy as np
import pytest

from train.experiments.steering import _longest_run, dominant_period, main, turn_response


def test_dominant_period_of_a_sine_with_a_mean():
    dt = 0.02
    t = np.arange(500) * dt  # 10 s: the period 1.25 s is the spectrum's 8th bin exactly
    x = 3e-4 + 4e-4 * np.sin(2 * math.pi * t / 1.25) + 1e-5 * np.sin(2 * math.pi * t / 0.1)
    assert dominant_period(x, dt) == pytest.approx(1.25, rel=1e-9)
    assert dominant_period(x[:7], dt) is None


def test_longest_run():
    m = np.array([1, 1, 0, 1, 1, 1, 0, 0, 1], dtype=bool)
    assert _longest_run(m) == slice(3, 6)
    assert _longest_run(np.array([0, 1, 1], dtype=bool)) == slice(1, 3)  # to the end
    assert _longest_run(np.zeros(3, dtype=bool)) == slice(0, 0)


def test_straight_on_the_floor_drives_forward_times_the_wheel_speed():
    t = turn_response("paper-pulse-floor", 0, 0.33, 0.0, 1.5)
    # 0.33 x 0.18 m/s x 1.5 s = 89.1 mm, the servos already at speed after 0.5 s of driving
    assert t["moved_along_heading_mm"] == pytest.approx(89.1, rel=0.03)
    assert abs(t["yaw_change_rad"]) < 1e-3


def test_facing_up_a_wall_a_spin_hardly_turns_and_slides_down():
    ceiling = turn_response("paper-sawtooth-ceiling", 600, 0.33, 1.0, 1.5)
    up = turn_response("wall-pulse", 1400, 0.33, 1.0, 1.5)  # on the climb, facing up
    assert ceiling["yaw_change_rad"] > 0.5  # a left turn
    assert abs(up["yaw_change_rad"]) < 0.1 * ceiling["yaw_change_rad"]
    assert up["moved_along_heading_mm"] < 0  # down the wall, against its heading


def test_leaning_into_the_turn_lets_a_spin_turn_the_robot_up_a_wall():
    """Facing straight up the wall a full spin hardly turns the robot; placed 0.47 rad (27 deg)
    to the left of the vertical, the same spin turns it on to the left, by more than ten times
    as much."""
    up = turn_response("wall-pulse", 1400, 0.33, 2.0, 2.0)
    leaning = turn_response("wall-pulse", 1400, 0.33, 2.0, 2.0, lean=0.47)
    assert leaning["yaw_change_rad"] > 10 * abs(up["yaw_change_rad"])
    assert leaning["yaw_change_rad"] > 0.5


def test_cli_needs_a_mode_and_checks_ranges(capsys):
    with pytest.raises(SystemExit):
        main([])
    with pytest.raises(SystemExit):
        main(["--turn", "wall-pulse", "--forward", "2"])
    assert "--forward=2.0 is out of range; allowed [-1, 1]" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["--turn", "wall-pulse", "--lean", "2"])
    assert "--lean=2.0 is out of range; allowed [-1.5, 1.5]" in capsys.readouterr().err


def test_an_episode_from_a_trajectory_point_runs_the_rest_of_the_path():
    from train.experiments.steering import steering_stats

    s = steering_stats("pid", "paper-sawtooth-ceiling", 0, noise=False, start_index=3200)
    assert s["end"] == "completed"
    # the path takes 84.5 s (the PID's completion time from the start); from point 3200
    # (0.02 s apart) 84.5 - 64.0 = 20.5 s are left
    assert s["length_s"] == pytest.approx(20.5, abs=0.05)
    assert s["steer_std"] > 0 and s["rms_mm"] < 2.0  # the start's +-5 mm jitter settles


def test_held_actions_change_only_every_kth_step_and_the_pid_keeps_p_ref_ahead():
    from train.experiments.steering import steering_stats

    free = steering_stats("pid", "paper-sawtooth-ceiling", 0, noise=False)
    held = steering_stats("pid", "paper-sawtooth-ceiling", 0, noise=False, hold=4)
    # the PID trails p_ref by its tracking error (~4 mm, docs/REPRODUCTION.md): p_ref is
    # ahead of it on every scan step
    assert free["behind_pct"] == 0.0 and 1.0 < free["ahead_mm"] < 20.0
    # held for 0.08 s its correction comes later: the line is held less tightly, even noise-free
    assert held["end"] == "completed" and held["rms_mm"] > free["rms_mm"]
    with pytest.raises(ValueError, match=r"--hold=9 is out of range; allowed an integer in "):
        steering_stats("pid", "paper-sawtooth-ceiling", 0, hold=9)


def test_the_hold_holds(monkeypatch):
    import train.experiments.steering as st
    from train.action_repeat import RepeatPolicy

    seen = []
    real = RepeatPolicy.predict

    def spy(self, observation, **kw):
        action, state = real(self, observation, **kw)
        seen.append(np.asarray(action, dtype=float).copy())
        return action, state

    monkeypatch.setattr(RepeatPolicy, "predict", spy)
    st.steering_stats("pid", "paper-sawtooth-ceiling", 0, noise=True, start_index=4100, hold=3)
    a = np.array(seen)
    changes = np.flatnonzero(np.any(a[1:] != a[:-1], axis=1)) + 1  # steps with a new action
    assert len(changes) > 10 and np.all(changes % 3 == 0)
