"""The steering's dead zone (``train.experiments.dead_zone``): the open-loop yaw rate of small
wheel-command differences, with the calibrated world's servos and with ideal ones."""

import pytest

from train.experiments.dead_zone import IDEAL_MISMATCH, main, yaw_rate

IDEAL = {"physics": {"servo": {"gain_mismatch": IDEAL_MISMATCH}}}
SCENE, SPEED = "paper-sawtooth-ceiling", 0.336  # a policy's mean wheel command on scan [-]


def test_ideal_wheels_turn_as_commanded_both_ways():
    # no-slip: d v_max / (2 b) = 0.04 * 0.18 / 0.2 = 0.036 rad/s; skidding turns at about half
    for d in (0.005, 0.04):
        right = yaw_rate(SCENE, 1001, d, 2.0, IDEAL, SPEED)
        left = yaw_rate(SCENE, 1001, -d, 2.0, IDEAL, SPEED)
        assert right == pytest.approx(-left, abs=5e-4)
        assert 0.3 < right / (d * 0.18 / 0.2) < 1.0
    assert abs(yaw_rate(SCENE, 1001, 0.0, 2.0, IDEAL, SPEED)) < 1e-4


def test_mismatched_wheels_have_a_dead_zone_on_seed_1001():
    # the same small difference that turns ideal wheels at ~0.004 rad/s does nothing here
    assert abs(yaw_rate(SCENE, 1001, 0.01, 2.0, None, SPEED)) < 5e-4
    assert abs(yaw_rate(SCENE, 1001, -0.01, 2.0, None, SPEED)) < 5e-4
    assert yaw_rate(SCENE, 1001, 0.04, 2.0, None, SPEED) > 0.015  # beyond it: a turn


def test_cli_prints_a_row_per_seed_and_checks_its_range(capsys):
    main(["--seeds", "1000", "--differences", "0.04", "--seconds", "1", "--speed", "0.336"])
    out = capsys.readouterr().out
    assert "| 1000 | +0.01" in out and "(+0.0360)" in out
    with pytest.raises(SystemExit):
        main(["--seconds", "0"])
    assert "--seconds=0.0 is out of range; allowed (0, 60]" in capsys.readouterr().err
