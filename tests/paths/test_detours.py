"""Coverage paths around obstacles: exact straight segments when clear, Bug2 detours otherwise."""

import numpy as np
import pytest

from vortex_env.config import RobotConfig
from vortex_env.paths import parse_obstacles, pulse, sawtooth

SAW = {"length": 0.6, "width": 0.1, "zeta": 0.05, "p_offset": 0.15, "s_offset": 0.30}
PULSE = {"length": 2.0, "width": 0.9, "zeta": 0.3, "p_offset": 0.25}
INFLATE = RobotConfig().half_diagonal  # 0.1665 m


def _samples(waypoints, per_segment=400):
    t = np.linspace(0.0, 1.0, per_segment)[:, None]
    return np.concatenate([a + t * (b - a) for a, b in zip(waypoints[:-1], waypoints[1:],
                                                            strict=True)])


def _is_subsequence(small, big):
    it = iter(big)
    return all(any(x == y for y in it) for x in small)


def test_far_obstacle_keeps_the_exact_path():
    plain = sawtooth(**SAW)
    far = sawtooth(**SAW, obstacles=[{"type": "circle", "center": (0.3, 1.0), "radius": 0.1}])
    np.testing.assert_array_equal(far.waypoints, plain.waypoints)
    assert far.names == plain.names and not far.detour.any()


def test_sawtooth_detours_around_a_circle_on_a_scan_line():
    obstacle = {"type": "circle", "center": (0.3, 0.025), "radius": 0.02}
    plain = sawtooth(**SAW)
    path = sawtooth(**SAW, obstacles=[obstacle])
    # the polyline stays outside the inflated obstacle everywhere
    d = np.hypot(*(_samples(path.waypoints) - [0.3, 0.025]).T)
    assert d.min() > 0.02 + INFLATE
    assert _is_subsequence(plain.names, path.names)
    detour_names = [n for n in path.names if "~" in n]
    assert "A1~1" in detour_names and "A2~1" in detour_names
    np.testing.assert_array_equal(path.waypoints[[path.names.index(n) for n in plain.names]],
                                  plain.waypoints)
    # A1 → A1~1 still runs along the scan line (and scans), the detour pieces do not
    i = path.names.index("A1")
    assert path.waypoints[i + 1, 1] == pytest.approx(0.025, abs=1e-12)
    assert path.scan_segments[i] and not path.detour[i]
    scan_kind = np.array([k == "scan" for k in path.kinds])
    assert np.all(path.scan_segments == (scan_kind & ~path.detour))
    assert path.detour[scan_kind].any() and path.kinds[i + 1] == "scan"
    # the trajectory scans only on the line
    traj = path.trajectory(0.02, v_scan=0.06)
    scan_pts = traj.points[traj.scan]
    assert set(np.round(scan_pts[:, 1], 9)) == {0.025, 0.075}
    assert np.all((scan_pts[:, 0] < 0.3 - 0.02 - INFLATE) | (scan_pts[:, 0] > 0.3 + 0.02 + INFLATE))
    assert np.hypot(*(traj.points - [0.3, 0.025]).T).min() > 0.02 + INFLATE


@pytest.mark.parametrize(
    "obstacle",
    [
        {"type": "rect", "center": (1.0, 0.45), "size": (0.1, 0.06), "angle_deg": 30},
        {"type": "polygon", "points": [(0.9, 0.4), (1.1, 0.42), (1.0, 0.5)]},
        {"type": "circle", "center": (1.0, 0.45), "radius": 0.08},
    ],
)
def test_paper_pulse_with_one_obstacle(obstacle):
    plain = pulse(**PULSE)
    path = pulse(**PULSE, obstacles=[obstacle])
    (shape,) = parse_obstacles([obstacle])
    assert shape.distance(_samples(path.waypoints)).min() > INFLATE
    assert _is_subsequence(plain.names, path.names)
    assert path.detour.sum() >= 2
    assert len(path.names) < len(plain.names) + 20  # simplified: a few detour vertices
    steps = np.hypot(*np.diff(path.waypoints, axis=0).T)
    assert steps.min() > 0


def test_rotated_area_with_obstacle():
    c, s = np.sqrt(3) / 2, 0.5  # cos 30°, sin 30°; centre at local (1.0, 0.45), on line 2
    centre = (1.0 + 1.0 * c - 0.45 * s, 0.5 + 1.0 * s + 0.45 * c)
    obstacle = {"type": "circle", "center": centre, "radius": 0.05}
    path = pulse(**PULSE, origin=(1.0, 0.5), yaw_deg=30, obstacles=[obstacle])
    d = np.hypot(*(_samples(path.waypoints) - obstacle["center"]).T)
    assert d.min() > 0.05 + INFLATE
    assert path.detour.any()


def test_obstacle_covering_a_waypoint_raises():
    with pytest.raises(ValueError, match=r"obstacles\[1\] \(circle\) covers waypoint A1 "):
        sawtooth(**SAW, inflate_radius=0.05, obstacles=[
            {"type": "circle", "center": (5, 5), "radius": 0.1},
            {"type": "circle", "center": (0.0, 0.025), "radius": 0.01},
        ])
    # within the inflation radius counts as covering
    with pytest.raises(ValueError, match="covers waypoint B1'"):
        pulse(**PULSE, obstacles=[{"type": "circle", "center": (2.25, 0.0), "radius": 0.01}])


def test_waypoint_too_close_to_plan_a_detour_raises():
    # A1 clears the inflated obstacle by 2.5 mm, but a detour needs ~3.4 cm more
    obstacle = {"type": "circle", "center": (0.19, 0.025), "radius": 0.001}
    with pytest.raises(ValueError, match="waypoint A1 is too close"):
        sawtooth(**SAW, inflate_radius=0.1865, obstacles=[obstacle])


def test_enclosed_waypoint_raises():
    walls = [
        {"type": "rect", "center": (-0.07, 0.025), "size": (0.02, 0.7)},
        {"type": "rect", "center": (0.67, 0.025), "size": (0.02, 0.7)},
        {"type": "rect", "center": (0.3, -0.31), "size": (0.8, 0.02)},
        {"type": "rect", "center": (0.3, 0.36), "size": (0.8, 0.02)},
    ]
    with pytest.raises(ValueError, match="no obstacle-free path from A1' to A1"):
        sawtooth(0.6, 0.05, 0.05, p_offset=0.15, s_offset=0.3, inflate_radius=0.02,
                 obstacles=walls)
