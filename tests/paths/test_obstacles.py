"""Obstacle dicts: parsing errors and distances."""

import math

import numpy as np
import pytest

from vortex_env.paths import parse_obstacle, parse_obstacles


def test_circle_distances():
    c = parse_obstacle({"type": "circle", "center": (1.0, 2.0), "radius": 0.5})
    np.testing.assert_allclose(c.distance([[1.0, 2.0], [4.0, 6.0]]), [0.0, 4.5])
    assert c.segment_distance(np.array([0.0, 3.0]), np.array([2.0, 3.0])) == pytest.approx(0.5)
    assert c.spec == {"type": "circle", "center": (1.0, 2.0), "radius": 0.5}


def test_rect_and_polygon_distances():
    r = parse_obstacle({"type": "rect", "center": (0.0, 0.0), "size": (2.0, 1.0),
                        "angle_deg": 90})
    # rotated by 90°: spans x in [-0.5, 0.5], y in [-1, 1]
    np.testing.assert_allclose(r.distance([[0.0, 0.9], [1.5, 0.0], [0.0, 3.0]]), [0, 1, 2],
                               atol=1e-12)
    p = parse_obstacle({"type": "polygon", "points": [(0, 0), (1, 0), (0, 1)]})
    np.testing.assert_allclose(p.distance([[0.2, 0.2], [2.0, 0.0], [1.0, 1.0]]),
                               [0.0, 1.0, math.sqrt(2) / 2])
    assert p.segment_distance(np.array([-1.0, 0.5]), np.array([2.0, 0.5])) == 0.0
    assert p.segment_distance(np.array([-1.0, 2.0]), np.array([2.0, 2.0])) == pytest.approx(1.0)
    assert p.segment_distance(np.array([0.1, 0.1]), np.array([0.2, 0.2])) == 0.0  # inside


@pytest.mark.parametrize(
    ("spec", "match"),
    [
        ({"type": "triangle"}, r"obstacles\[0\]: unknown obstacle type 'triangle'"),
        ({"center": (0, 0), "radius": 1}, "unknown obstacle type None"),
        ({"type": "circle", "center": (0, 0), "radius": 1, "radus": 2},
         r"unknown obstacles\[0\] \(circle\) key 'radus'"),
        ({"type": "circle", "center": (0, 0), "radius_m": 1}, "did you mean 'radius'"),
        ({"type": "circle", "center": (0, 0)}, "missing the key 'radius'"),
        ({"type": "circle", "center": (0, 0), "radius": 0.0}, r"obstacles\[0\]\.radius=0\.0"),
        ({"type": "circle", "center": (0, math.nan), "radius": 1}, "center"),
        ({"type": "circle", "center": (0, 0, 0), "radius": 1}, "center"),
        ({"type": "rect", "center": (0, 0), "size": (1, -1)}, r"size\[h\]"),
        ({"type": "rect", "center": (0, 0), "size": (1, 1), "angle_deg": math.inf}, "angle_deg"),
        ({"type": "rect", "center": (0, 0), "size": (1, 1), "angle": 3}, "'angle'"),
        ({"type": "polygon", "points": [(0, 0), (1, 0)]}, "2 vertices"),
        ({"type": "polygon", "points": [(0, 0), (1, 0), (2, 0)]}, "no area"),
        ({"type": "polygon", "points": [(0, 0), (2, 0), (2, 2), (1, -1), (0, 2)]},
         r"edges 0 and 2 cross"),  # self-intersecting (concave is allowed)
        ({"type": "polygon", "points": "abc"}, "points"),
        ("circle", "must be a dict"),
    ],
)
def test_bad_obstacles(spec, match):
    with pytest.raises(ValueError, match=match):
        parse_obstacles([spec])


def test_obstacles_must_be_a_sequence():
    with pytest.raises(ValueError, match="sequence"):
        parse_obstacles({"type": "circle", "center": (0, 0), "radius": 1})
    assert parse_obstacles(None) == ()


def test_a_small_polygon_far_from_the_origin_has_its_area():
    from vortex_env.paths.obstacles import parse_obstacle

    tri = [(1e8, 1e8), (1e8 + 1.0, 1e8), (1e8, 1e8 + 1.0)]  # 0.5 m^2 at 100,000 km
    shape = parse_obstacle({"type": "polygon", "points": tri})
    assert shape.distance(np.array([[1e8 + 0.2, 1e8 + 0.2]]))[0] <= 0.0  # inside it
