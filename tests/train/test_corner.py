"""train.experiments.corner: the first turn of p_ref and how a robot went through it, on a
hand-built L-shaped path."""

import math

import numpy as np
import pytest

from train.evaluate import TRACE_KEYS, Trace
from train.experiments.corner import _line_angle, first_turn, turn_summary

DT = 0.1  # [s]


def _l_path():
    """p_ref along +x for 1 m (0.1 m steps), standing 3 steps at the corner, then along +y."""
    ref = [(0.1 * k, 0.0) for k in range(11)] + [(1.0, 0.0)] * 3
    ref += [(1.0, 0.1 * k) for k in range(1, 41)]
    return np.array(ref)


def test_first_turn_is_the_first_step_off_the_first_direction():
    ref = _l_path()
    assert first_turn(ref) == 13  # step 13 -> 14 is the first along +y (10-12 stand still)
    assert first_turn(ref[:14]) is None  # straight, then still: no turn
    assert first_turn(ref, angle=math.pi / 2) is None  # a 90° turn is not more than 90°


def test_turn_summary_measures_the_slide_back_and_the_overshoot_from_the_corner():
    ref = _l_path()
    n = len(ref)
    pos = ref.copy()
    pos[13:23] = [(1.03, -0.05)] * 10  # 30 mm past the corner, 50 mm back (down) from it
    trace = Trace({k: [0.0] * n for k in TRACE_KEYS})
    trace.data["time"] = [DT * i for i in range(n)]
    trace.data["x"], trace.data["y"] = list(pos[:, 0]), list(pos[:, 1])
    trace.data["ref_x"], trace.data["ref_y"] = list(ref[:, 0]), list(ref[:, 1])
    trace.data["yaw"] = [0.0] * n
    trace.data["v_ref"] = [1.0] * n  # 0.1 m per 0.1 s
    s = turn_summary(trace, {"termination_reason": "completed", "coverage": 1.0})
    assert s["turn_time_s"] == pytest.approx(1.3)
    assert s["back_m"] == pytest.approx(0.05)
    assert s["overshoot_m"] == pytest.approx(0.03)
    # 3 s after the turn (index 43) it is back on p_ref at y = 3.0 m, from y = -0.05 m at it
    assert s["speed_out_m_s"] == pytest.approx((3.0 + 0.05) / 3.0)
    assert s["heading_off_rad"] == pytest.approx(math.pi / 2)  # yaw 0 against a +y line
    assert s["end"] == "completed" and s["end_after_turn_s"] == pytest.approx(DT * (n - 1 - 13))


def test_line_angle_takes_either_way_along_the_line():
    d = np.array([1.0, 0.0])
    assert _line_angle(0.0, d) == pytest.approx(0.0)
    assert _line_angle(math.pi, d) == pytest.approx(0.0, abs=1e-7)  # driven backwards
    assert _line_angle(0.3, d) == pytest.approx(0.3)
    assert _line_angle(math.pi - 0.3, d) == pytest.approx(0.3)
