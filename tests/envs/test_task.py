"""The coverage task without the env: which steps the sensor's coverage is credited on."""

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
    task.idx = int(np.flatnonzero(np.asarray(task._seg) == j)[0])


def test_coverage_is_credited_on_the_scan_line_and_its_straight_continuation(task):
    cell = TaskConfig().coverage_cell
    assert task._total_cells == 2 * int(np.ceil(0.6 / cell))  # two 0.6 m lines
    one = 1.0 / task._total_cells
    _at_segment(task, "A1")  # scan A1 (0, 0.025) -> B1 (0.6, 0.025)
    assert task.update_coverage((0.30, 0.03)) == pytest.approx(one)  # 5 mm off: inside zeta/2
    assert task.update_coverage((0.30, 0.03)) == 0.0  # that cell is taken
    assert task.update_coverage((0.20, 0.051)) == 0.0  # 26 mm off: outside the swath
    _at_segment(task, "B1'")  # run-out, on the line's extension: a robot lagging p_ref
    assert task.update_coverage((0.55, 0.025)) == pytest.approx(one)
    _at_segment(task, "B1''")  # the return to A2'' crosses back within zeta/2 of line 1
    assert task.update_coverage((0.45, 0.025)) == 0.0  # the sensor records on scan lines only
    assert task.n_covered == 2
