"""Reference-state initialisation (``reset(options={"start": ...})``, ``vortex_env.envs.start``):
the episode starts where asked, facing the way the path is driven, with p_ref and the coverage
there; the same seed gives the same start and episode; bad values are errors naming the key."""

import math

import gymnasium as gym
import numpy as np
import pytest

from baselines import PIDPolicy
from vortex_env.envs.start import CORNER_LEAD_S, corner_points, facing

EXACT = {"start_position_jitter": 0.0, "start_yaw_jitter": 0.0}


def _sawtooth(**kw):
    return gym.make("vortex_env:VortexSawtooth-v0", disable_env_checker=True, **kw)


def _pulse(**kw):
    return gym.make("vortex_env:VortexPulse-v0", disable_env_checker=True, **kw)


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def _start_on_the_first_scan_line():
    """``(env, k, obs, info)`` after a reset at trajectory point ``k``, 40 points into the
    first scan line (A1 -> B1: +x), with no jitter."""
    env = _sawtooth()
    env.reset(seed=0)
    k = int(np.flatnonzero(env.unwrapped.trajectory.scan)[40])
    obs, info = env.reset(seed=0, options={"start_index": k, **EXACT})
    return env, k, obs, info


def test_start_index_puts_p_ref_on_that_point():
    env, k, _, info = _start_on_the_first_scan_line()
    u = env.unwrapped
    assert u.task.idx == k and info["start_index"] == k
    np.testing.assert_array_equal(info["reference"], u.trajectory.points[k])


def test_start_index_puts_the_robot_on_that_point():
    env, k, _, info = _start_on_the_first_scan_line()
    np.testing.assert_allclose(info["position"], env.unwrapped.trajectory.points[k], atol=1e-9)
    assert info["tracking_error"] == pytest.approx(0.0, abs=1e-9)


def test_a_start_on_a_scan_line_faces_along_it():
    _, _, _, info = _start_on_the_first_scan_line()
    assert info["yaw"] == pytest.approx(0.0, abs=1e-9)  # the scan lines run along +x


def test_the_observations_progress_entry_reads_the_start_index():
    from vortex_env.envs import observation as O

    env, k, obs, _ = _start_on_the_first_scan_line()
    # not the start's 0
    assert obs[O.PROGRESS] == pytest.approx(k / (len(env.unwrapped.trajectory) - 1), abs=1e-6)


def test_a_start_on_the_sawtooth_return_faces_against_it_to_drive_backwards():
    env = _sawtooth()
    u = env.unwrapped
    env.reset(seed=0)
    path = u.path
    j = path.kinds.index("return")  # B1'' -> A2'': back along -x and up one line
    d = path.waypoints[j + 1] - path.waypoints[j]
    k = int(np.flatnonzero(np.asarray(u.trajectory.segment_index) == j)[5])
    _, info = env.reset(seed=0, options={"start_index": k, **EXACT})
    travel = math.atan2(d[1], d[0])  # ~pi - atan(zeta / (length + 2 (p + s)))
    assert abs(travel) > 2.5  # the return runs along -x
    assert _wrap(info["yaw"] - (travel + math.pi)) == pytest.approx(0.0, abs=1e-9)
    assert abs(info["yaw"]) < 0.2  # i.e. still facing +x, as on the scan lines


def test_pulse_even_lines_are_faced_along_minus_x():
    env = _pulse()
    u = env.unwrapped
    env.reset(seed=0)
    path = u.path
    j = [i for i, kind in enumerate(path.kinds) if kind == "scan"][1]  # C1 -> D1: the 2nd line
    assert path.waypoints[j + 1][0] < path.waypoints[j][0]  # it runs along -x
    k = int(np.flatnonzero(np.asarray(u.trajectory.segment_index) == j)[10])
    _, info = env.reset(seed=1, options={"start_index": k, **EXACT})
    assert abs(_wrap(info["yaw"] - math.pi)) < 1e-9


def test_drawn_starts_respect_the_jitter_ranges():
    env = _sawtooth()
    u = env.unwrapped
    for s in range(20):
        _, info = env.reset(seed=s, options={"start": "random", "start_position_jitter": 0.01,
                                             "start_yaw_jitter": 0.1})
        k = info["start_index"]
        assert 0 <= k <= len(u.trajectory) - 2
        dx, dy = info["position"] - u.trajectory.points[k]
        assert max(abs(dx), abs(dy)) <= 0.01 + 1e-12
        assert abs(_wrap(info["yaw"] - facing(u.task, k))) <= 0.1 + 1e-12


def _run(seed, opt):
    """The start index and the 31 positions of a reset with ``opt`` and 30 fixed steps."""
    env = _sawtooth()
    _, info = env.reset(seed=seed, options=opt)
    k = info["start_index"]
    trail = [info["position"].copy()]
    for _ in range(30):
        _, _, _, _, info = env.step(np.array([0.3, 0.25], dtype=np.float32))
        trail.append(info["position"].copy())
    return k, np.array(trail)


@pytest.mark.parametrize("start", ["random", "corner", "segment"])
def test_same_seed_same_start_and_episode(start):
    k1, t1 = _run(4, {"start": start})
    k2, t2 = _run(4, {"start": start})
    assert k1 == k2
    np.testing.assert_array_equal(t1, t2)


def test_the_seed_draws_the_random_start_point():
    starts = {_run(s, {"start": "random"})[0] for s in range(5)}
    assert len(starts) > 1


def test_start_options_apply_to_one_reset_only():
    env = _sawtooth()
    _, info = env.reset(seed=0, options={"start": "random"})
    assert info["start_index"] > 0
    _, info = env.reset(seed=0)
    assert env.unwrapped.task.idx == 0 and "start_index" not in info
    np.testing.assert_allclose(info["position"], env.unwrapped.trajectory.points[0])


def _start_on_the_last_scan_line():
    """``(env, obs, info)`` after a reset at the last scan line's first point of the paper
    sawtooth shortened to 0.2 m lines."""
    env = _sawtooth(scenario="paper-sawtooth-ceiling", area_length=0.2)
    u = env.unwrapped
    env.reset(seed=0)
    j = [i for i, kind in enumerate(u.path.kinds) if kind == "scan"][-1]
    k = int(np.flatnonzero(np.asarray(u.trajectory.segment_index) == j)[0])
    obs, info = env.reset(seed=0, options={"start_index": k})
    return env, obs, info


def test_coverage_of_the_lines_before_the_start_counts():
    """The paper sawtooth has 2 equal lines: a start on the last covers half the cells."""
    env, _, info = _start_on_the_last_scan_line()
    u = env.unwrapped
    n_lines = round(u.scenario.area_width / u.scenario.zeta)
    assert n_lines == 2
    assert info["coverage"] == pytest.approx(0.5, abs=1e-9)


def test_the_pid_from_the_last_line_completes_to_full_coverage():
    env, obs, _ = _start_on_the_last_scan_line()
    pid = PIDPolicy(env)
    pid.reset()
    while True:
        action, _ = pid.predict(obs)
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    assert info["termination_reason"] == "completed"
    assert info["coverage"] == pytest.approx(1.0)


def test_corner_starts_lie_just_before_a_turn():
    env = _pulse()
    u = env.unwrapped
    env.reset(seed=0)
    lead = round(CORNER_LEAD_S / u.trajectory.ts)
    seg = np.asarray(u.trajectory.segment_index)
    heading = np.array(u.task.view.seg_heading)
    pool = corner_points(u.task)
    assert len(pool) > 0
    for k in pool:
        ahead = seg[k: k + lead + 1]
        turns = np.abs(_wrap(heading[ahead] - heading[seg[k]]))
        assert turns.max() > math.radians(45), k  # a 90 deg corner within 2 s ahead
    for s in range(10):
        _, info = env.reset(seed=s, options={"start": "corner"})
        assert info["start_index"] in set(pool.tolist())


def test_start_lag_puts_the_robot_behind_p_ref_on_the_path():
    """``start_lag``: p_ref at the drawn point, the robot on the scan line behind it, by a
    distance drawn in [0, 0.03] m (the line is straight there: the gap is the distance along
    the path, to within a point's spacing), facing along the line; the same seed, the same
    draw."""
    env, k, _, _ = _start_on_the_first_scan_line()
    u = env.unwrapped
    k = int(np.flatnonzero(u.trajectory.scan)[400])  # 400 points (~0.05 m) into the line
    spacing = float(np.max(np.hypot(*np.diff(u.trajectory.points[k - 60:k + 1], axis=0).T)))
    gaps = []
    for s in range(8):
        _, info = env.reset(seed=s, options={"start_index": k, "start_lag": 0.03, **EXACT})
        np.testing.assert_array_equal(info["reference"], u.trajectory.points[k])
        gap = np.asarray(info["reference"]) - np.asarray(info["position"])
        assert gap[1] == pytest.approx(0.0, abs=1e-9)  # on the line (y of p_ref)
        assert -spacing <= gap[0] <= 0.03 + spacing  # behind p_ref along +x, within the lag
        assert info["yaw"] == pytest.approx(0.0, abs=1e-9)
        gaps.append(gap[0])
    assert max(gaps) - min(gaps) > 0.01  # drawn, not fixed
    _, again = env.reset(seed=3, options={"start_index": k, "start_lag": 0.03, **EXACT})
    np.testing.assert_array_equal(again["position"],
                                  np.asarray(u.trajectory.points[k]) - [gaps[3], 0.0])


def test_start_lag_zero_draws_nothing_the_same_start_as_without_it():
    env = _sawtooth()
    _, a = env.reset(seed=5, options={"start": "random"})
    _, b = env.reset(seed=5, options={"start": "random", "start_lag": 0.0})
    assert a["start_index"] == b["start_index"]
    np.testing.assert_array_equal(a["position"], b["position"])
    assert a["yaw"] == b["yaw"]


def test_point_behind_measures_the_distance_along_the_trajectory():
    """The last point at least the distance before, by the trajectory's length summed here
    point by point (the pulse's points: pauses, where they repeat, and a corner)."""
    from vortex_env.envs.start import point_behind

    env = _pulse()
    env.reset(seed=0)
    task = env.unwrapped.task
    pts = np.asarray(env.unwrapped.trajectory.points)
    assert point_behind(task, 700, 0.0) == 700
    assert point_behind(task, 5, 10.0) == 0  # a trajectory shorter than the distance
    d = np.hypot(*np.diff(pts, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(d)])
    j = point_behind(task, 700, 0.02)
    assert s[700] - s[j] >= 0.02 > s[700] - s[j + 1]


@pytest.mark.parametrize("options, match", [
    ({"start": "middle"}, r"start='middle'; allowed one of \['begin', 'random'"),
    ({"start_index": -1}, r"start_index=-1 must be an int in \[0, n - 2\]"),
    ({"start_index": 1.5}, r"start_index=1.5 must be an int"),
    ({"start_index": True}, r"start_index=True must be an int"),
    ({"start": "random", "start_index": 3}, "exclude each other"),
    ({"start": "random", "start_position_jitter": 0.2},
     r"start_position_jitter=0.2 is out of range; allowed \[0, 0.05\] m"),
    ({"start": "random", "start_yaw_jitter": -0.1},
     r"start_yaw_jitter=-0.1 is out of range; allowed \[0, 0.5\] rad"),
    ({"start": "random", "start_lag": 0.3},
     r"start_lag=0.3 is out of range; allowed \[0, 0.2\] m"),
    ({"star_index": 3}, "star_index"),  # a typo: the unknown-key error, which names it
])
def test_bad_start_options_are_errors_naming_the_key(options, match):
    env = _sawtooth()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=match):
        env.reset(seed=0, options=options)


def test_a_start_index_past_the_end_is_an_error_naming_the_range():
    env = _sawtooth()
    env.reset(seed=0)
    n = len(env.unwrapped.trajectory)
    with pytest.raises(ValueError, match=rf"start_index={n - 1} is out of range; allowed "
                                         rf"\[0, {n - 2}\]"):
        env.reset(seed=0, options={"start_index": n - 1})


def test_a_start_index_past_the_new_scenarios_end_leaves_the_scenario_unswitched():
    env = _sawtooth()
    u = env.unwrapped
    env.reset(seed=0)
    n = len(u.trajectory)
    # checked against the new scenario's trajectory, before anything is switched
    before = u.scenario
    with pytest.raises(ValueError, match="start_index=.* is out of range"):
        env.reset(seed=0, options={"scenario": "paper-pulse-floor", "area_length": 0.2,
                                   "start_index": n})
    assert u.scenario is before
