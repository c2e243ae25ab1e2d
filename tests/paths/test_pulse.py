"""Pulse waypoints (paper Fig. 8 area), rotation, odd/even lines, pauses on request."""

import math

import numpy as np
import pytest

from vortex_env.paths import pulse

# paper Section V-B: 2 x 0.9 m, zeta 0.3 m; P_offset 0.25 m (SPEC §7)
AREA = (2.0, 0.9, 0.3)

NAMES = ("A1'", "A1", "B1", "B1'", "C1'", "C1", "D1", "D1'", "A2'", "A2", "B2", "B2'")
# lines at y = 0.15, 0.45, 0.75; x = -0.25, 0, 2, 2.25 (reversed on line 2)
WAYPOINTS = np.array([
    [-0.25, 0.15], [0.0, 0.15], [2.0, 0.15], [2.25, 0.15],
    [2.25, 0.45], [2.0, 0.45], [0.0, 0.45], [-0.25, 0.45],
    [-0.25, 0.75], [0.0, 0.75], [2.0, 0.75], [2.25, 0.75],
])
KINDS = ("align", "scan", "overrun", "shift", "align", "scan", "overrun", "shift",
         "align", "scan", "overrun")


def test_paper_waypoints_names_kinds():
    path = pulse(*AREA, p_offset=0.25)
    assert path.names == NAMES
    np.testing.assert_allclose(path.waypoints, WAYPOINTS, rtol=0, atol=1e-9)
    assert path.kinds == KINDS
    assert path.n_lines == 3
    assert path.s_offset is None
    assert path.scan_segments.tolist() == [k == "scan" for k in KINDS]
    # pauses are only candidates at the primed points; none by default
    assert path.pause_points.tolist() == [True, False, False, True] * 3
    assert path.default_pause == 0.0
    np.testing.assert_allclose(path.scan_lines[1], [[2.0, 0.45], [0.0, 0.45]], atol=1e-12)


def test_even_number_of_lines_ends_with_c_d_line():
    path = pulse(2.0, 0.6, 0.3, p_offset=0.25)
    assert path.names == NAMES[:8]
    np.testing.assert_allclose(path.waypoints[-1], [-0.25, 0.45], atol=1e-12)


def test_single_line():
    path = pulse(1.0, 0.3, 0.3, p_offset=0.2)
    assert path.names == ("A1'", "A1", "B1", "B1'")
    np.testing.assert_allclose(path.waypoints, [[-0.2, 0.15], [0, 0.15], [1, 0.15], [1.2, 0.15]])


def test_rotated_and_shifted_area_rotates_every_waypoint():
    c, s = math.sqrt(3) / 2, 0.5  # cos 30°, sin 30°
    path = pulse(*AREA, origin=(0.5, 1.5), yaw_deg=30, p_offset=0.25)
    x, y = WAYPOINTS.T
    expected = np.column_stack([0.5 + c * x - s * y, 1.5 + s * x + c * y])
    np.testing.assert_allclose(path.waypoints, expected, rtol=0, atol=1e-9)
    # B1 = (2, 0.15) by hand
    np.testing.assert_allclose(path.waypoints[2], [0.5 + 2 * c - 0.075, 1.5 + 1.0 + 0.15 * c])


def test_pause_on_request_at_primed_points():
    path = pulse(*AREA, p_offset=0.25)
    assert not (path.trajectory(0.02, v_scan=0.06).labels == "pause").any()
    traj = path.trajectory(0.02, v_scan=0.06, pause=0.5)
    # 6 primed waypoints x 0.5 s / 0.02 s = 6 x 25 pause points
    assert int((traj.labels == "pause").sum()) == 150
    np.testing.assert_allclose(traj.points[traj.labels == "pause"][:25], [[-0.25, 0.15]] * 25)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"zeta": 0.0}, "zeta"),
        ({"zeta": 1.0}, r"zeta=1\.0 .*allowed \(0\.0, 0\.9\]"),
        ({"zeta": 0.4}, "zeta"),
        ({"p_offset": 0.12}, r"p_offset=0\.12 .*allowed \[0\.125"),
        ({"width": -0.9}, "width"),
        ({"length": 0}, "length"),
        ({"yaw_deg": math.nan}, "yaw_deg"),
    ],
)
def test_bad_parameters(kwargs, match):
    args = {"length": 2.0, "width": 0.9, "zeta": 0.3, "p_offset": 0.25, **kwargs}
    with pytest.raises(ValueError, match=match):
        pulse(**args)
