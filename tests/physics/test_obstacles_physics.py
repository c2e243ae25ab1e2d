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


@pytest.mark.parametrize("points", [L_SHAPE, L_SHAPE[::-1]])  # either winding
def test_the_convex_pieces_tile_a_concave_polygon_exactly(points):
    # the L's area: 0.2 + 0.8 * 0.2 = 0.36 m^2
    area = sum(pymunk.Poly(None, piece).area for piece in convex_pieces(points))
    assert area == pytest.approx(0.36, abs=1e-12)


def test_a_convex_polygon_stays_one_piece():
    square = [(0, 0), (1, 0), (1, 1), (0, 1)]
    assert len(convex_pieces(square)) == 1


def test_a_circle_obstacle_stops_the_robot_at_its_front_face():
    """docs/API.md: obstacles are "solid in the physics". Driving at full speed into a circle of
    radius 0.05 m at (0.4, 0), the robot's box (length L = 0.25 m, SPEC §1) stops when its front
    face x + L/2 touches the circle's nearest point x = 0.4 - 0.05: centre x = 0.35 - 0.125
    = 0.225 m. Free, the same 5 s at 0.18 m/s would take it ~0.9 m."""
    from vortex_env.config import PhysicsConfig
    from vortex_env.physics.surface import Surface
    from vortex_env.physics.world import COLLISION_SLOP, World

    cfg = PhysicsConfig()
    assert cfg.robot.length == 0.25
    steps = int(round(5.0 / cfg.sim.control_dt))
    circle = {"type": "circle", "center": (0.4, 0.0), "radius": 0.05}
    free = World(cfg, Surface.from_degrees(0))
    free.reset((0.0, 0.0), 0.0, 0.0)
    w = World(cfg, Surface.from_degrees(0), obstacles=[circle])
    w.reset((0.0, 0.0), 0.0, 0.0)
    max_x = deepest = 0.0
    for _ in range(steps):
        free.step(1.0, 1.0, 0.0)
        w.step(1.0, 1.0, 0.0)
        max_x = max(max_x, w.robot.position[0])
        deepest = max(deepest, w.penetration())
    assert free.robot.position[0] > 0.8  # without the obstacle it would have passed it
    contact_x = 0.4 - 0.05 - 0.25 / 2  # 0.225 m
    # stalled against it, its wheels slipping (traction mu_k m g = 10.8 N pushing): the overlap
    # stays at the solver's slop (0.1 mm) plus the impact transient; "solid" = under 1 mm
    assert max_x == pytest.approx(contact_x, abs=1e-3)
    assert w.robot.position[0] == pytest.approx(contact_x, abs=5 * COLLISION_SLOP)
    assert deepest < 1e-3
    assert abs(w.robot.position[1]) < 1e-4 and abs(w.robot.yaw) < 1e-3  # head-on: no deflection
    assert abs(w.robot.forward_speed()) < 1e-3  # stalled


@pytest.mark.parametrize(("ob", "field"), [({"type": "circle", "center": (0, 0)}, "radius"),
                                           ({"type": "rect", "size": (0.1, 0.1)}, "center"),
                                           ({"type": "polygon"}, "points")])
def test_an_obstacle_without_a_field_is_an_error_that_names_it(ob, field):
    space = pymunk.Space()
    with pytest.raises(ValueError, match=rf"obstacles\[1\].*{field}"):
        obstacle_shapes(space.static_body, [{"type": "circle", "center": (1, 1), "radius": 0.1},
                                            ob])
