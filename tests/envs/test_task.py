"""The coverage task without the env: which steps the sensor's coverage is credited on."""

import math

import numpy as np
import pytest

from vortex_env import paths
from vortex_env.config import TaskConfig
from vortex_env.envs.task import CoverageTask


@pytest.fixture
def task():
    path = paths.sawtooth(0.6, 0.1, 0.05, p_offset=0.15, s_offset=0.30)
    traj = path.trajectory(0.02, v_scan=0.06, v_transit=0.06, pause=1.0)
    return CoverageTask(path, traj, TaskConfig(), "time", 0.05)


def _at_segment(task, name):
    """Put p_ref on the first trajectory point of the segment that starts at waypoint ``name``."""
    j = task.path.names.index(name)
    task.idx = int(np.flatnonzero(np.asarray(task.view.seg) == j)[0])


def test_each_scan_line_has_one_cell_per_coverage_cell_length(task):
    cell = TaskConfig().coverage_cell
    assert task._total_cells == 2 * int(np.ceil(0.6 / cell))  # two 0.6 m lines


def test_coverage_is_credited_within_half_a_swath_of_the_scan_line(task):
    _at_segment(task, "A1")  # scan A1 (0, 0.025) -> B1 (0.6, 0.025)
    one = 1.0 / task._total_cells
    assert task.update_coverage((0.30, 0.03)) == pytest.approx(one)  # 5 mm off: inside zeta/2


def test_coverage_is_not_credited_outside_the_swath(task):
    _at_segment(task, "A1")
    assert task.update_coverage((0.20, 0.051)) == 0.0  # 26 mm off: outside the swath


def test_a_covered_cell_is_not_credited_again(task):
    _at_segment(task, "A1")
    task.update_coverage((0.30, 0.03))
    assert task.update_coverage((0.30, 0.03)) == 0.0  # that cell is taken


def test_coverage_is_credited_on_the_scan_lines_straight_continuation(task):
    _at_segment(task, "B1'")  # run-out, on the line's extension: a robot lagging p_ref
    one = 1.0 / task._total_cells
    assert task.update_coverage((0.55, 0.025)) == pytest.approx(one)


def test_coverage_is_not_credited_on_the_return(task):
    _at_segment(task, "B1''")  # the return to A2'' crosses back within zeta/2 of line 1
    assert task.update_coverage((0.45, 0.025)) == 0.0  # the sensor records on scan lines only


def test_n_covered_counts_the_credited_cells(task):
    _at_segment(task, "A1")
    task.update_coverage((0.30, 0.03))  # credited
    task.update_coverage((0.30, 0.03))  # taken
    task.update_coverage((0.20, 0.051))  # outside the swath
    _at_segment(task, "B1'")
    task.update_coverage((0.55, 0.025))  # credited
    _at_segment(task, "B1''")
    task.update_coverage((0.45, 0.025))  # the return
    assert task.n_covered == 2


def test_cross_track_against_the_sawtooth_geometry(task):
    """Signed distance to the polyline of p_ref's segment and its two neighbours, left of travel
    positive. Waypoints (SPEC §5, zeta 0.05 m): line 1 at y = 0.025 from A1'' (-0.45) through
    A1' (-0.15), A1 (0), B1 (0.6), B1' (0.75) to B1'' (1.05), all travelled along +x; then the
    return from B1'' (1.05, 0.025) to A2'' (-0.45, 0.075), and line 2 at y = 0.075."""
    _at_segment(task, "A1")  # scan A1 -> B1, travel +x: left is +y
    assert task.cross_track((0.30, 0.030)) == pytest.approx(0.005, abs=1e-12)
    assert task.cross_track((0.30, 0.020)) == pytest.approx(-0.005, abs=1e-12)
    assert task.cross_track((0.30, 0.025)) == pytest.approx(0.0, abs=1e-12)
    # past B1 (x = 0.6) the next segment B1 -> B1' (x 0.6-0.75) is nearest: 5 mm, not the
    # hypot(0.1, 0.005) = 0.1001 m to A1 -> B1's end point
    assert task._segment_distance((0.70, 0.030), task.view.seg[task.idx]) == pytest.approx(
        math.hypot(0.1, 0.005), abs=1e-12)
    assert task.cross_track((0.70, 0.030)) == pytest.approx(0.005, abs=1e-12)
    assert task.cross_track((0.70, 0.020)) == pytest.approx(-0.005, abs=1e-12)
    # beyond B1' (two segments ahead) only the distance to its end point remains: 0.85 - 0.75
    assert abs(task.cross_track((0.85, 0.025))) == pytest.approx(0.10, abs=1e-12)

    _at_segment(task, "B1''")  # the return: direction (-1.5, 0.05), length
    length = math.hypot(1.5, 0.05)  # sqrt(2.2525) = 1.500833 m
    # midway, x = 0.3: the return line is at y = 0.025 + 0.05 * (1.05 - 0.3) / 1.5 = 0.05
    assert task.cross_track((0.30, 0.050)) == pytest.approx(0.0, abs=1e-12)
    # at (-0.40, y), 0.05 m before A2'': relative to B1'' d = (-1.45, y - 0.025), and the
    # signed distance is (u x d) = (-1.5 (y - 0.025) - 0.05 (-1.45)) / length
    #   y = 0.070: (-0.0675 + 0.0725) / length = +0.005 / length = +3.33 mm, nearer than line 2
    #   (the next segment A2'' -> A2', 5 mm below it): the return segment counts
    assert task.cross_track((-0.40, 0.070)) == pytest.approx(0.005 / length, abs=1e-12)
    #   y = 0.080: (-0.0825 + 0.0725) / length = -6.66 mm to the return, but line 2's segment
    #   A2'' -> A2' (travel +x) is 5 mm away on its left: +5 mm, the neighbour's side
    assert task._segment_distance((-0.40, 0.080), task.view.seg[task.idx]) == pytest.approx(
        -0.01 / length, abs=1e-12)
    assert task.cross_track((-0.40, 0.080)) == pytest.approx(0.005, abs=1e-12)
