"""The identification command: its score, its parameter setter, and the method on a small grid."""

import json
import math

import pytest

import train.calibrate as cal
from train.calibrate import (
    BOUNDS,
    GROUP_METRICS,
    MOTION_PARAMETER,
    QUICK_GRIDS,
    TARGETS,
    CalibrateArgs,
    calibrate,
    fit_bounds,
    score,
    with_values,
    within_bounds,
)
from vortex_env.config import PhysicsConfig


def test_score_is_the_sum_of_squared_misses_in_units_of_the_scale():
    at_target = {k: t for k, (t, _, _) in TARGETS.items()}
    assert score(at_target, tuple(TARGETS)) == 0.0
    # the first peak 0.72 against 0.70, scale 0.01: a miss of 2 scales, 4; e_F 0.6 against
    # 0.8, scale 0.2: 1 scale, 1
    off = {**at_target, "first_peak_throttle": 0.72, "p95_abs_force_error_N": 0.6}
    assert score(off, GROUP_METRICS["force"]) == pytest.approx(4.0 + 1.0)


def _bounded(heading, tracking, completed=1.0):
    return {"worst_max_abs_heading_scan_rad": heading, "worst_max_tracking_error_scan_mm": tracking,
            "completed": completed}


def test_within_bounds_is_the_papers_bounds_on_the_worst_seed():
    assert BOUNDS["max_abs_heading_scan_rad"][0] == 0.1  # "does not exceed +-0.1 rad"
    assert BOUNDS["max_tracking_error_scan_mm"][0] == 4.0  # "under 4 mm"
    assert within_bounds(_bounded(0.1, 3.99))  # at the heading bound: "does not exceed"
    assert not within_bounds(_bounded(0.1, 4.0))  # at the tracking bound: not "under"
    assert not within_bounds(_bounded(0.101, 3.0))
    assert not within_bounds(_bounded(0.05, 3.0, completed=0.8))  # a seed did not complete


def test_fit_bounds_takes_the_largest_noise_within_the_bounds(monkeypatch):
    # a made-up world whose worst heading is 250 rad per m of noise: 0.1 rad at 0.4 mm
    def fake(physics, seeds):
        sigma = physics.sensors.position_sigma
        return _bounded(250.0 * sigma, 3.0)

    monkeypatch.setattr(cal, "fig7_metrics", fake)
    log = []
    best = fit_bounds(PhysicsConfig(), (0.0005, 0.0001, 0.0003, 0.0004), 5, log)
    assert best == {MOTION_PARAMETER: 0.0004}  # 0.0005 gives 0.125 rad: outside
    assert [r["within_bounds"] for r in log] == [True, True, True, False]  # sorted grid
    monkeypatch.setattr(cal, "fig7_metrics", lambda p, s: _bounded(0.2, 3.0))
    with pytest.raises(RuntimeError, match="position_sigma"):
        fit_bounds(PhysicsConfig(), (0.0001,), 5, [])


def test_with_values_sets_nested_fields_and_rejects_unknown_ones():
    p = with_values(PhysicsConfig(), {"edf.tau": 0.2, "sensors.position_sigma": 3e-4})
    assert (p.edf.tau, p.sensors.position_sigma) == (0.2, 3e-4)
    assert p.robot == PhysicsConfig().robot
    with pytest.raises(ValueError, match="taux"):
        with_values(PhysicsConfig(), {"edf.taux": 0.2})


@pytest.mark.slow
def test_calibrate_picks_the_least_score_then_the_largest_noise_within_bounds(tmp_path):
    result = calibrate(CalibrateArgs(seeds=1, quick=True, out=str(tmp_path)))
    log = result["grid"]
    assert len(log) == sum(len(list(_points(g))) for g in QUICK_GRIDS.values())
    force = QUICK_GRIDS["force"]
    rows = [r for r in log if set(r["values"]) == set(force)]
    best = min(rows, key=lambda r: r["score"])
    assert {k: result["identified"][k] for k in force} == best["values"]
    assert all(math.isfinite(r["score"]) for r in rows)  # every quick point completes
    motion = [r for r in log if set(r["values"]) == {MOTION_PARAMETER}]
    within = [r["values"][MOTION_PARAMETER] for r in motion if r["within_bounds"]]
    assert result["identified"][MOTION_PARAMETER] == max(within)
    saved = json.loads((tmp_path / "calibration.json").read_text())
    assert saved["identified"] == result["identified"]
    assert saved["fig7"]["completed"] == 1.0


def _points(grid):
    import itertools

    return itertools.product(*grid.values())
