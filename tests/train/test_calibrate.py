"""The identification command: its score, its parameter setter, and the method on a small grid."""

import json
import math

import pytest

from train.calibrate import (
    GROUP_METRICS,
    QUICK_GRIDS,
    TARGETS,
    CalibrateArgs,
    calibrate,
    score,
    with_values,
)
from vortex_env.config import PhysicsConfig


def test_score_is_the_sum_of_squared_misses_in_units_of_the_scale():
    at_target = {k: t for k, (t, _, _) in TARGETS.items()}
    assert score(at_target, tuple(TARGETS)) == 0.0
    # the first peak 0.72 against 0.70, scale 0.01: a miss of 2 scales, 4; e_F 0.6 against
    # 0.8, scale 0.2: 1 scale, 1
    off = {**at_target, "first_peak_throttle": 0.72, "p95_abs_force_error_N": 0.6}
    assert score(off, GROUP_METRICS["force"]) == pytest.approx(4.0 + 1.0)
    assert score(off, GROUP_METRICS["motion"]) == 0.0  # not this group's figures


def test_with_values_sets_nested_fields_and_rejects_unknown_ones():
    p = with_values(PhysicsConfig(), {"edf.tau": 0.2, "sensors.position_sigma": 3e-4})
    assert (p.edf.tau, p.sensors.position_sigma) == (0.2, 3e-4)
    assert p.robot == PhysicsConfig().robot
    with pytest.raises(ValueError, match="taux"):
        with_values(PhysicsConfig(), {"edf.taux": 0.2})


@pytest.mark.slow
def test_calibrate_picks_the_least_score_of_each_group(tmp_path):
    result = calibrate(CalibrateArgs(seeds=1, quick=True, out=str(tmp_path)))
    log = result["grid"]
    assert len(log) == sum(len(list(_points(g))) for g in QUICK_GRIDS.values())
    for grid in QUICK_GRIDS.values():
        rows = [r for r in log if set(r["values"]) == set(grid)]
        best = min(rows, key=lambda r: r["score"])
        assert {k: result["identified"][k] for k in grid} == best["values"]
        assert all(math.isfinite(r["score"]) for r in rows)  # every quick point completes
    saved = json.loads((tmp_path / "calibration.json").read_text())
    assert saved["identified"] == result["identified"]
    assert saved["fig7"]["completed"] == 1.0


def _points(grid):
    import itertools

    return itertools.product(*grid.values())
