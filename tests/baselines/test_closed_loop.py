"""The reference controller on the real physics, against the paper's figures (SPEC §7).

Shortened areas keep CI fast; every requirement is the one of the full experiment.
"""

import numpy as np
import pytest

from baselines import PIDPolicy
from train.evaluate import make_env, rollout

SEEDS = (0, 1)


def _run(scenario, seed, **kw):
    env = make_env(scenario, **kw)
    metrics, trace = rollout(env, PIDPolicy(env), seed)
    env.close()
    return metrics, trace


@pytest.mark.parametrize("seed", SEEDS)
def test_sawtooth_ceiling_meets_the_paper(seed):
    m, trace = _run("paper-sawtooth-ceiling", seed, area_length=0.3)
    assert m["success"]
    assert m["max_cross_track_scan_mm"] < 4.0
    assert m["max_abs_heading_scan_rad"] <= 0.1
    assert m["mean_adhesion_ref_N"] == pytest.approx(36.0, abs=2.0)  # m g (K + 1) = 35.99 N
    f, fr, t = trace.array("adhesion_force"), trace.array("adhesion_ref"), trace.array("time")
    assert np.mean(np.abs(f - fr)[t > 5.0] <= 1.0) >= 0.95
    assert m["mean_throttle"] == pytest.approx(0.64, abs=0.04)  # (36 / 70)^(2/3) = 0.642
    assert m["first_peak_throttle"] > m["mean_throttle"]


@pytest.mark.parametrize("seed", SEEDS)
def test_pulse_floor_meets_the_paper(seed):
    m, _ = _run("paper-pulse-floor", seed, area_length=1.0, area_width=0.6)  # 2 lines, 3 corners
    assert m["success"]
    assert m["max_cross_track_scan_mm"] <= 6.0
    assert m["mean_speed_scan_mps"] == pytest.approx(0.06, abs=0.005)
    assert m["max_abs_heading_scan_rad"] <= 0.1


@pytest.mark.parametrize("inclination", [45.0, 90.0, 135.0])
def test_wall_sawtooth_horizontal_lines(inclination):
    m, _ = _run("wall-sawtooth", 0, area_length=0.3, inclination_deg=inclination)
    assert m["success"], m["termination_reason"]
    assert m["max_cross_track_scan_mm"] <= 10.0


def test_literal_paper_loop_reverses_at_pulse_corners():
    """The paper's Eq. 5 taken literally reverses onto the next line at a 90 deg corner and
    loses the path; the shipped controller's additions are what fixes it (SPEC §6)."""
    from baselines import ControllerConfig

    env = make_env("paper-pulse-floor", area_length=1.0, area_width=0.6)
    m, _ = rollout(env, PIDPolicy(env, ControllerConfig.paper()), 0)
    assert not m["success"]
