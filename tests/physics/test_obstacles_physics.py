"""Obstacles in the physics are the shapes the planner sees, concave ones included."""

import pymunk
import pytest

from vortex_env.physics.world import convex_pieces, obstacle_shapes

#: an L: 1 m legs, 0.2 m thick, its notch is the square (0.2, 1) x (0.2, 1)
L_SHAPE = [(0, 0), (1, 0), (1, 0.2), (0.2, 0.2), (0.2, 1), (0, 1)]


def _solid(shapes, point):
    return any(s.point_query(point).distance < 0 for s in shapes)


@pytest.mark.parametrize("points", [L_SHAPE, L_SHAPE[::-1]])  # either winding
def test_a_concave_polygon_is_solid_where_it_is_and_nowhere_else(points):
    space = pymunk.Space()
    shapes = obstacle_shapes(space.static_body, [{"type": "polygon", "points": points}])
    space.add(*shapes)  # as World does (a shape's geometry is cached when it joins a space)
    assert _solid(shapes, (0.1, 0.9)) and _solid(shapes, (0.9, 0.1))  # in the legs
    assert not _solid(shapes, (0.6, 0.6))  # in the notch: a single pymunk.Poly (its hull) fills it
    # the pieces tile the L exactly: their areas sum to 0.2 + 0.8 * 0.2 = 0.36 m^2
    area = sum(pymunk.Poly(None, piece).area for piece in convex_pieces(points))
    assert area == pytest.approx(0.36, abs=1e-12)


def test_a_convex_polygon_stays_one_piece():
    square = [(0, 0), (1, 0), (1, 1), (0, 1)]
    assert len(convex_pieces(square)) == 1
