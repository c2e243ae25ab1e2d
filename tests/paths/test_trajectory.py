"""Trajectories: step lengths, pauses, durations and scan flags by hand."""

import math

import numpy as np
import pytest

from vortex_env.paths import build_trajectory, pulse, sawtooth

TS, V = 0.02, 0.06  # control period [s], paper speed [m/s]
STEP = TS * V  # l = 1.2 mm


@pytest.fixture(scope="module")
def paper_sawtooth():
    return sawtooth(0.6, 0.1, 0.05, p_offset=0.15, s_offset=0.30)


def test_paper_sawtooth_point_count_and_duration(paper_sawtooth):
    traj = paper_sawtooth.trajectory(TS, v_scan=V, v_transit=V, pause=1.0)
    # steps per segment ceil(len / 1.2 mm): 0.30 → 250, 0.15 → 125, 0.60 → 500,
    # return sqrt(1.5² + 0.05²) = 1.50083 m → 1250.7 → 1251
    per_line = [250, 125, 500, 125, 250]
    steps = per_line + [1251] + per_line
    pauses = 8 * 50  # A'', A', B', B'' on two lines, 1 s / 0.02 s each
    k = 1 + sum(steps) + pauses
    assert k == 4152
    assert len(traj) == k
    assert traj.duration == pytest.approx(83.04, abs=1e-9)
    moving = traj.labels != "pause"
    counts = np.bincount(traj.segment_index[moving][1:], minlength=11)
    assert counts.tolist() == steps
    # the default pause of the sawtooth is 1 s
    assert len(paper_sawtooth.trajectory(TS, v_scan=V)) == k


def test_step_lengths_are_exactly_l_except_into_waypoints(paper_sawtooth):
    traj = paper_sawtooth.trajectory(TS, v_scan=V, pause=1.0)
    steps = np.hypot(*np.diff(traj.points, axis=0).T)
    into_pause = traj.labels[1:] == "pause"
    np.testing.assert_array_equal(steps[into_pause], 0.0)
    wp = paper_sawtooth.waypoints
    at_waypoint = np.array([np.any(np.all(p == wp, axis=1)) for p in traj.points[1:]])
    regular = ~into_pause & ~at_waypoint
    np.testing.assert_allclose(steps[regular], STEP, rtol=1e-9)
    last = ~into_pause & at_waypoint
    assert np.all(steps[last] <= STEP * (1 + 1e-9))
    assert last.sum() == 11  # one arrival per segment
    # the return's last step: 1.50083 m - 1250 · 1.2 mm
    ret_last = math.hypot(1.5, 0.05) - 1250 * STEP
    assert np.any(np.isclose(steps[last], ret_last, rtol=0, atol=1e-12))
    np.testing.assert_array_equal(traj.points[0], wp[0])
    np.testing.assert_array_equal(traj.points[-1], wp[-1])


def test_pause_runs(paper_sawtooth):
    traj = paper_sawtooth.trajectory(TS, v_scan=V, pause=1.0)
    pause = traj.labels == "pause"
    assert int(pause.sum()) == 400
    starts = np.flatnonzero(pause & ~np.r_[False, pause[:-1]])
    assert len(starts) == 8
    for s in starts:
        assert pause[s : s + 50].all() and not pause[s + 50 : s + 51].any()
        held = np.repeat(traj.points[s - 1 : s], 50, axis=0)
        np.testing.assert_array_equal(traj.points[s : s + 50], held)
    assert np.all(traj.v_ref[pause] == 0.0)
    assert not traj.scan[pause].any()
    # the first run is at A1'' right after the first point
    assert starts[0] == 1


def test_scan_flag_exactly_on_scan_segments(paper_sawtooth):
    traj = paper_sawtooth.trajectory(TS, v_scan=V, v_transit=2 * V)
    assert int(traj.scan.sum()) == 1000  # 2 lines x 0.6 m / 1.2 mm
    pts = traj.points[traj.scan]
    assert np.all((pts[:, 0] > 0) & (pts[:, 0] <= 0.6 + 1e-12))
    assert set(np.round(pts[:, 1], 12)) == {0.025, 0.075}
    assert np.all(traj.labels[traj.scan] == "scan")
    assert np.all(traj.kinds[traj.scan] == "scan")
    assert set(traj.labels[~traj.scan]) == {"transit", "pause"}
    np.testing.assert_allclose(traj.v_ref[traj.scan], V)
    np.testing.assert_allclose(traj.v_ref[traj.labels == "transit"], 2 * V)
    # A1 itself (end of the align segment) is not a scan point, B1 is
    a1 = np.flatnonzero(np.all(traj.points == [0.0, 0.025], axis=1))
    b1 = np.flatnonzero(np.all(traj.points == [0.6, 0.025], axis=1))
    assert not traj.scan[a1].any() and traj.scan[b1].all()


def test_faster_transit_count(paper_sawtooth):
    traj = paper_sawtooth.trajectory(TS, v_scan=V, v_transit=0.12, pause=1.0)
    # transit step 2.4 mm: 0.30 → 125, 0.15 → 62.5 → 63, return 1.50083 / 2.4 mm → 626
    per_line = 125 + 63 + 500 + 63 + 125
    assert len(traj) == 1 + 2 * per_line + 626 + 400


def test_paper_pulse_duration():
    traj = pulse(2.0, 0.9, 0.3, p_offset=0.25).trajectory(TS, v_scan=V)
    # align/overrun 0.25 m → 208.3 → 209, scan 2 m → 1666.7 → 1667, shift 0.3 m → 250
    k = 1 + 3 * (209 + 1667 + 209) + 2 * 250
    assert len(traj) == k == 6756
    assert traj.duration == pytest.approx(135.12, abs=1e-9)
    assert int(traj.scan.sum()) == 3 * 1667


def test_long_area_builds_vectorised():
    path = sawtooth(100.0, 0.1, 0.05, p_offset=0.15, s_offset=0.30)
    traj = path.trajectory(TS, v_scan=V, pause=0.0)
    # per line 0.3/l + 0.15/l + 100/l + 0.15/l + 0.3/l = 250 + 125 + 83334 + 125 + 250
    ret = math.ceil(math.hypot(100.9, 0.05) / STEP)
    assert len(traj) == 1 + 2 * (250 + 125 + 83334 + 125 + 250) + ret


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"pause": 0.03}, r"pause=0\.03 s must be a whole multiple of ts=0\.02"),
        ({"pause": -1.0}, "pause"),
        ({"ts": 0.0}, "ts"),
        ({"ts": math.nan}, "ts"),
        ({"v_scan": 0.0}, "v_scan"),
        ({"v_transit": -0.1}, "v_transit"),
    ],
)
def test_bad_trajectory_parameters(paper_sawtooth, kwargs, match):
    args = {"ts": TS, "v_scan": V, **kwargs}
    with pytest.raises(ValueError, match=match):
        paper_sawtooth.trajectory(args.pop("ts"), **args)


def test_build_trajectory_directly():
    traj = build_trajectory(np.array([[0.0, 0.0], [0.05, 0.0], [0.05, 0.025]]),
                            kinds=("scan", "shift"), scan=np.array([True, False]),
                            pause_points=np.array([False, True, False]),
                            ts=0.1, v_scan=0.1, v_transit=0.2, pause=0.2)
    # scan: 0.05 m / 0.01 m = 5 steps; pause 2 points; shift 0.025 / 0.02 → 2 steps
    np.testing.assert_allclose(traj.points[:, 0], [0, .01, .02, .03, .04, .05, .05, .05, .05, .05])
    np.testing.assert_allclose(traj.points[-2:, 1], [0.02, 0.025])
    assert traj.labels.tolist() == ["transit"] + ["scan"] * 5 + ["pause"] * 2 + ["transit"] * 2
    assert traj.segment_index.tolist() == [0] * 8 + [1, 1]
    with pytest.raises(ValueError, match="coincide"):
        build_trajectory(np.zeros((2, 2)), kinds=("scan",), scan=[True],
                         pause_points=[False, False], ts=0.1, v_scan=0.1)


def test_point_count_is_bounded_and_every_segment_has_a_step(paper_sawtooth):
    with pytest.raises(ValueError, match=r"8.3e\+13 points \(ts=1e-12 s"):
        paper_sawtooth.trajectory(1e-12, v_scan=0.06)  # it tried to allocate 546 TiB
    with pytest.raises(ValueError, match="allowed <= 1e\\+07"):
        paper_sawtooth.trajectory(0.02, v_scan=0.06, pause=1e6)
    fast = paper_sawtooth.trajectory(0.02, v_scan=1e300)  # each segment in one step
    # the start point, one step per segment (11), and 4 pauses of 1 s (400 points)
    assert len(fast.points) == 1 + (len(paper_sawtooth.waypoints) - 1) + 400
