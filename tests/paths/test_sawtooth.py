"""Sawtooth waypoints (paper Fig. 7 area), rotation and parameter checks."""

import math

import numpy as np
import pytest

from vortex_env.paths import sawtooth

# paper Section V-A: 0.6 x 0.1 m, zeta 0.05 m; P_offset 0.15 m, S_offset 0.30 m (SPEC §7)
AREA = (0.6, 0.1, 0.05)
OFFSETS = {"p_offset": 0.15, "s_offset": 0.30}

NAMES = ("A1''", "A1'", "A1", "B1", "B1'", "B1''", "A2''", "A2'", "A2", "B2", "B2'", "B2''")
# x = -p - s, -p, 0, L, L + p, L + p + s; lines at y = 0.025 and 0.075
WAYPOINTS = np.array([
    [-0.45, 0.025], [-0.15, 0.025], [0.0, 0.025], [0.6, 0.025], [0.75, 0.025], [1.05, 0.025],
    [-0.45, 0.075], [-0.15, 0.075], [0.0, 0.075], [0.6, 0.075], [0.75, 0.075], [1.05, 0.075],
])
KINDS = ("approach", "align", "scan", "overrun", "runout", "return",
         "approach", "align", "scan", "overrun", "runout")


def test_paper_waypoints_names_kinds():
    path = sawtooth(*AREA, **OFFSETS)
    assert path.names == NAMES
    np.testing.assert_allclose(path.waypoints, WAYPOINTS, rtol=0, atol=1e-9)
    assert path.kinds == KINDS
    assert path.n_lines == 2
    assert path.scan_segments.tolist() == [k == "scan" for k in KINDS]
    assert not path.detour.any()
    # pauses at A'', A', B', B''
    assert path.pause_points.tolist() == [True, True, False, False, True, True] * 2
    np.testing.assert_allclose(path.scan_lines, [[[0, 0.025], [0.6, 0.025]],
                                                 [[0, 0.075], [0.6, 0.075]]], atol=1e-12)
    np.testing.assert_allclose(path.corners, [[0, 0], [0.6, 0], [0.6, 0.1], [0, 0.1]])
    np.testing.assert_allclose(path.segment_lengths[:5], [0.30, 0.15, 0.6, 0.15, 0.30])
    assert path.segment_lengths[5] == pytest.approx(math.hypot(1.5, 0.05), abs=1e-12)


def test_rotated_and_shifted_area_rotates_every_waypoint():
    origin, c, s = np.array([1.0, -2.0]), math.sqrt(3) / 2, 0.5  # cos 30°, sin 30°
    path = sawtooth(*AREA, origin=tuple(origin), yaw_deg=30, **OFFSETS)
    x, y = WAYPOINTS.T
    expected = np.column_stack([1.0 + c * x - s * y, -2.0 + s * x + c * y])
    np.testing.assert_allclose(path.waypoints, expected, rtol=0, atol=1e-9)
    # A1 = (0, 0.025) by hand: (1 - 0.0125, -2 + 0.025·√3/2)
    np.testing.assert_allclose(path.waypoints[2], [0.9875, -2.0 + 0.025 * c], atol=1e-12)
    assert path.names == NAMES
    np.testing.assert_allclose(path.corners[2], [1.0 + 0.6 * c - 0.1 * s, -2 + 0.3 + 0.1 * c])


def test_robot_length_sets_offset_minimum():
    with pytest.raises(ValueError, match=r"p_offset=0\.15 .*allowed \[0\.2, inf"):
        sawtooth(*AREA, robot_length=0.4, p_offset=0.15, s_offset=0.5)
    with pytest.raises(ValueError, match=r"s_offset=0\.3 .*allowed \[0\.4"):
        sawtooth(*AREA, robot_length=0.4, p_offset=0.2, s_offset=0.3)
    # the minima themselves are allowed (L = 0.25 m by default)
    assert len(sawtooth(*AREA, p_offset=0.125, s_offset=0.25).names) == 12


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"zeta": 0.0}, r"zeta=0\.0 is out of range; allowed \(0\.0, 0\.1\]"),
        ({"zeta": -0.05}, "zeta"),
        ({"zeta": 0.2}, r"zeta=0\.2 .*allowed \(0\.0, 0\.1\]"),
        ({"zeta": 0.03}, r"zeta=0\.03 must divide width=0\.1"),
        ({"zeta": math.nan}, "zeta"),
        ({"length": 0.0}, "length"),
        ({"length": -1.0}, "length"),
        ({"length": math.inf}, "length"),
        ({"width": 0.0}, "width"),
        ({"p_offset": 0.1}, r"p_offset=0\.1 .*allowed \[0\.125"),
        ({"s_offset": 0.2}, r"s_offset=0\.2 .*allowed \[0\.25"),
        ({"s_offset": math.nan}, "s_offset"),
        ({"origin": (math.nan, 0.0)}, "origin"),
        ({"origin": (1.0, 2.0, 3.0)}, "origin"),
        ({"yaw_deg": math.inf}, "yaw_deg"),
        ({"robot_length": 0.0}, "robot_length"),
        ({"inflate_radius": -0.1}, "inflate_radius"),
        ({"grid_resolution": 0.0}, "grid_resolution"),
    ],
)
def test_bad_parameters(kwargs, match):
    args = {"length": 0.6, "width": 0.1, "zeta": 0.05, **OFFSETS, **kwargs}
    with pytest.raises(ValueError, match=match):
        sawtooth(**args)


def test_arrays_are_read_only():
    path = sawtooth(*AREA, **OFFSETS)
    with pytest.raises(ValueError):
        path.waypoints[0, 0] = 1.0
