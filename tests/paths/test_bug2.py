"""Bug2 on grids, line cells, simplification and metres <-> cells."""

import numpy as np
import pytest

from vortex_env.paths import (
    Grid,
    bug2,
    cells_to_metres,
    line_cells,
    metres_to_cells,
    rasterise,
    segment_cells,
    simplify_cells,
)


def _assert_valid_path(path, occ, start, goal):
    assert tuple(path[0]) == start and tuple(path[-1]) == goal
    steps = np.abs(np.diff(path, axis=0))
    assert np.all(steps.max(axis=1) == 1)  # each step to one of the 8 neighbours
    assert not occ[path[:, 1], path[:, 0]].any()


def test_line_cells_by_hand():
    assert line_cells((0, 0), (3, 0)).tolist() == [[0, 0], [1, 0], [2, 0], [3, 0]]
    assert line_cells((2, 5), (2, 2)).tolist() == [[2, 5], [2, 4], [2, 3], [2, 2]]
    assert line_cells((0, 0), (2, 2)).tolist() == [[0, 0], [1, 1], [2, 2]]
    # y = x/3 passes the corner (1.5, 0.5): a diagonal step there
    assert line_cells((0, 0), (3, 1)).tolist() == [[0, 0], [1, 0], [2, 1], [3, 1]]
    assert line_cells((0, 0), (4, 2)).tolist() == [
        [0, 0], [1, 0], [1, 1], [2, 1], [3, 1], [3, 2], [4, 2]]
    assert line_cells((4, 2), (0, 0)).tolist() == line_cells((0, 0), (4, 2)).tolist()[::-1]
    assert line_cells((1, 1), (1, 1)).tolist() == [[1, 1]]


def test_straight_line_without_obstacle():
    occ = np.zeros((10, 20), dtype=bool)
    path = bug2(occ, (2, 3), (12, 3))
    assert path.tolist() == [[x, 3] for x in range(2, 13)]
    path = bug2(occ, (1, 1), (7, 4))
    assert path.tolist() == line_cells((1, 1), (7, 4)).tolist()


def test_around_a_box():
    occ = np.zeros((20, 30), dtype=bool)
    occ[5:15, 10:16] = True  # rows y 5..14, cols x 10..15
    start, goal = (3, 10), (25, 10)
    path = bug2(occ, start, goal)
    _assert_valid_path(path, occ, start, goal)
    # left-hand wall following going +x passes below the box (y < 5), then back on y = 10
    assert path[:, 1].min() == 4 and path[:, 1].max() == 10
    assert path[-6:, 1].tolist() == [10] * 6
    # the other way round it passes above the box
    back = bug2(occ, goal, start)
    _assert_valid_path(back, occ, goal, start)
    assert back[:, 1].max() == 15


def test_around_a_rasterised_inflated_box():
    grid = Grid((0.0, 0.0), 0.01, (60, 100))
    occ = rasterise([{"type": "rect", "center": (0.5, 0.3), "size": (0.1, 0.2)}], grid, 0.05)
    start, goal = (5, 30), (95, 30)
    path = bug2(occ, start, goal)
    _assert_valid_path(path, occ, start, goal)


def test_diagonal_m_line_crossed_at_a_corner():
    # centre cell occupied, m-line the diagonal (0,2)-(1,1)-(2,0): the follower's diagonal step
    # (1,0)->(2,1) would jump over the goal cell; it steps onto the m-line there instead
    occ = np.zeros((3, 3), dtype=bool)
    occ[1, 1] = True
    assert bug2(occ, (0, 2), (2, 0)).tolist() == [[0, 2], [0, 1], [1, 0], [2, 0]]
    occ = np.zeros((9, 9), dtype=bool)
    occ[3:6, 3:6] = True  # a 3x3 block on the diagonal m-line
    _assert_valid_path(bug2(occ, (1, 7), (7, 1)), occ, (1, 7), (7, 1))


def test_leave_point_blocked_again_is_a_new_hit_point():
    # two single cells on the vertical m-line x = 2, one free cell apart: the follower meets
    # the m-line between them, whose next cell is blocked by the second one
    occ = np.zeros((8, 5), dtype=bool)
    occ[3, 2] = occ[5, 2] = True
    path = bug2(occ, (2, 0), (2, 7))
    _assert_valid_path(path, occ, (2, 0), (2, 7))
    assert [2, 4] in path.tolist()  # the cell between the two obstacles, on the m-line


def test_goal_walled_in_raises():
    occ = np.zeros((20, 20), dtype=bool)
    occ[8:13, 8:13] = True
    occ[9:12, 9:12] = False  # a hollow box, goal inside
    with pytest.raises(ValueError, match="unreachable"):
        bug2(occ, (2, 10), (10, 10))
    with pytest.raises(ValueError, match="unreachable"):
        bug2(occ, (10, 10), (2, 10))


def test_start_or_goal_inside_obstacle_raises():
    occ = np.zeros((10, 10), dtype=bool)
    occ[4:6, 4:6] = True
    with pytest.raises(ValueError, match=r"start=\(4, 4\) is inside an obstacle"):
        bug2(occ, (4, 4), (8, 8))
    with pytest.raises(ValueError, match="goal"):
        bug2(occ, (0, 0), (5, 5))
    with pytest.raises(ValueError, match="outside the grid"):
        bug2(occ, (0, 0), (10, 0))
    with pytest.raises(ValueError, match="bool"):
        bug2(occ.astype(int), (0, 0), (1, 1))


def test_grid_edge_counts_as_occupied():
    occ = np.zeros((5, 10), dtype=bool)
    occ[0:4, 5] = True  # a wall from the bottom edge, gap at y = 4
    path = bug2(occ, (2, 1), (8, 1))
    _assert_valid_path(path, occ, (2, 1), (8, 1))
    assert path[:, 1].max() == 4
    occ[4, 5] = True  # the wall now spans the grid
    with pytest.raises(ValueError, match="unreachable"):
        bug2(occ, (2, 1), (8, 1))


def test_simplify_cells():
    occ = np.zeros((10, 10), dtype=bool)
    straight = np.array([[x, 2] for x in range(8)])
    assert simplify_cells(straight, occ).tolist() == [0, 7]
    corner = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [3, 1], [3, 2], [3, 3]])
    assert simplify_cells(corner, occ).tolist() == [0, 3, 6]
    assert simplify_cells(corner, occ, tolerance=3.0).tolist() == [0, 6]
    keep = np.zeros(7, dtype=bool)
    keep[1] = True
    assert simplify_cells(corner, occ, tolerance=3.0, keep=keep).tolist() == [0, 1, 6]
    occ[2, 2] = True  # the chord (0,0)-(3,3) now crosses the occupied cell (2, 2)
    assert simplify_cells(corner, occ, tolerance=3.0).tolist() == [0, 3, 6]


def test_metres_cells_round_trip():
    origin, h = (-0.5, 1.0), 0.01
    pts = np.array([[-0.5, 1.0], [-0.495, 1.0149], [0.123, 1.2049]])
    cells = metres_to_cells(pts, origin, h)
    assert cells.tolist() == [[0, 0], [0, 1], [62, 20]]
    np.testing.assert_allclose(cells_to_metres(cells, origin, h),
                               [[-0.495, 1.005], [-0.495, 1.015], [0.125, 1.205]])
    grid = Grid.covering((0.0, 0.0), (1.0, 0.5), 0.1)
    assert grid.shape == (6, 11)
    np.testing.assert_allclose(grid.to_metres(grid.to_cells([[0.33, 0.47]])), [[0.35, 0.45]])


def test_segment_cells_with_mid_parameters():
    cells, t = segment_cells((0.0, 0.0), (3.0, 0.0))
    assert cells.tolist() == [[0, 0], [1, 0], [2, 0], [3, 0]]
    np.testing.assert_allclose(t, [1 / 12, 1 / 3, 2 / 3, 11 / 12])


def test_rasterise_circle_by_hand():
    grid = Grid((0.0, 0.0), 0.1, (11, 11))
    occ = rasterise([{"type": "circle", "center": (0.55, 0.55), "radius": 0.1}], grid, 0.0)
    # occupied where the centre is within 0.1 + 0.1·√2/2 = 0.1707 m of (0.55, 0.55)
    assert occ[5, 5] and occ[5, 6] and occ[6, 6] and occ[4, 4]
    assert not occ[5, 7] and not occ[7, 6]
    assert occ[0, :].all() and occ[:, -1].all()  # border
    assert int(occ[1:-1, 1:-1].sum()) == 9


def _reachable(occ, start, goal):
    """Breadth-first search over the 8 neighbours: whether ``goal`` can be reached at all."""
    ny, nx = occ.shape
    seen, frontier = {start}, [start]
    while frontier:
        nxt = []
        for x, y in frontier:
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    c = (x + dx, y + dy)
                    if 0 <= c[0] < nx and 0 <= c[1] < ny and not occ[c[1], c[0]] and c not in seen:
                        seen.add(c)
                        nxt.append(c)
        frontier = nxt
    return goal in seen


def test_bug2_agrees_with_breadth_first_reachability_on_random_grids():
    rng = np.random.default_rng(0)
    checked = unreachable = 0
    for _ in range(300):
        ny, nx = (int(v) for v in rng.integers(5, 25, 2))
        occ = np.zeros((ny, nx), dtype=bool)
        for _ in range(int(rng.integers(0, 8))):  # boxes
            cx, cy = int(rng.integers(0, nx)), int(rng.integers(0, ny))
            w, h = (int(v) for v in rng.integers(1, 8, 2))
            occ[max(0, cy - h // 2):cy + h // 2 + 1, max(0, cx - w // 2):cx + w // 2 + 1] = True
        if rng.random() < 0.3:
            occ |= rng.random(occ.shape) < 0.15  # scattered single cells
        free = np.argwhere(~occ)
        if len(free) < 2:
            continue
        start, goal = (tuple(int(v) for v in free[rng.integers(len(free))][::-1])
                       for _ in range(2))
        if _reachable(occ, start, goal):
            _assert_valid_path(bug2(occ, start, goal), occ, start, goal)
        else:
            unreachable += 1
            with pytest.raises(ValueError, match="unreachable"):
                bug2(occ, start, goal)
        checked += 1
    assert checked > 250 and unreachable > 10  # both kinds of case were drawn
