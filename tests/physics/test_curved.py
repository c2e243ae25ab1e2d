"""Wheel loads of the rigid chassis on a cylinder and the skirt's adhesion loss (curved.py), against
numbers worked out by hand. Robot: m = 2.21 kg, a = 0.09 m, b = 0.10 m, h = 0.04 m; tyre stiffness
k = 2e4 N/m; fuselage R = 1.88 m. No pymunk here."""

import math

import pytest

from vortex_env.config import CurvatureConfig, G, PhysicsConfig
from vortex_env.physics.curved import (
    ChassisWarp,
    adhesion_factor,
    curvature,
    flat_loads,
    lift_radius,
    sagitta,
    warp_load,
    wheel_loads,
)

A, B, H, K = 0.09, 0.10, 0.04, 2.0e4
R_FUSELAGE = 1.88
W = 2.21 * G  # the robot's weight, 21.6801 N
N_SIDE = 60.0  # a normal force on the fuselage's side (alpha = 90 deg: N = F_VA) [N]


def test_the_defaults_are_the_documented_ones():
    c, r = CurvatureConfig(), PhysicsConfig().robot
    assert (c.wheel_stiffness, r.wheel_a, r.wheel_b, r.com_height) == (K, A, B, H)


def test_along_and_across_the_axis_the_loads_are_the_flat_panels():
    # side of the fuselage, gravity's in-plane part (0, -m g) in the unrolled frame.
    # heading 0 (along the axis): body force (0, -21.6801 N): dy = -21.6801 * 0.04 / (4 * 0.10)
    # = -2.16801 N on each left wheel: FL = RL = 15 - 2.16801 = 12.83199, FR = RR = 17.16801 N
    loads = wheel_loads(R_FUSELAGE, "outside", A, B, 0.0, N_SIDE, (0.0, -W), H, K)
    assert loads == pytest.approx((12.83199, 17.16801, 12.83199, 17.16801), abs=1e-9)
    # heading 90 deg (across): body force (-21.6801, 0) N: dx = -21.6801 * 0.04 / 0.36
    # = -2.40890 N on each front wheel: FL = FR = 12.59110, RL = RR = 17.40890 N
    loads = wheel_loads(R_FUSELAGE, "outside", A, B, math.pi / 2, N_SIDE, (-W, 0.0), H, K)
    assert loads == pytest.approx((12.59110, 12.59110, 17.40890, 17.40890), abs=1e-9)
    # and the same as a flat panel's, whatever the side
    for side in ("outside", "inside"):
        for heading, force in ((0.0, (0.0, -W)), (math.pi / 2, (-W, 0.0))):
            assert wheel_loads(R_FUSELAGE, side, A, B, heading, N_SIDE, force, H, K) == \
                pytest.approx(flat_loads(N_SIDE, force, A, B, H), abs=1e-9)


def test_the_warp_load_by_hand():
    # w = -k kappa a b sin(2 psi) / 2 = -2e4 * (1/1.88) * 0.09 * 0.10 / 2 = -47.8723 N at 45 deg
    assert warp_load(1 / R_FUSELAGE, A, B, math.pi / 4, K) == pytest.approx(-47.87234, abs=1e-4)
    assert warp_load(-1 / R_FUSELAGE, A, B, math.pi / 4, K) == pytest.approx(47.87234, abs=1e-4)
    assert curvature(R_FUSELAGE, "outside") == pytest.approx(1 / 1.88)
    assert curvature(R_FUSELAGE, "inside") == pytest.approx(-1 / 1.88)
    assert curvature(math.inf, "outside") == 0.0


def test_a_small_oblique_heading_keeps_four_wheels_down():
    # psi = 5 deg, no in-plane force: w = -47.8723 sin(10 deg) = -8.31294 N; N/4 = 15 N:
    # FL = RR = 15 - 8.31294 = 6.68706, FR = RL = 23.31294 N (the diagonal on the ridge gains)
    loads = wheel_loads(R_FUSELAGE, "outside", A, B, math.radians(5), N_SIDE, (0.0, 0.0), H, K)
    assert loads == pytest.approx((6.68706, 23.31294, 23.31294, 6.68706), abs=1e-4)


def test_at_45_degrees_on_the_side_three_wheels_carry_the_robot():
    """Side of the fuselage, heading 45 deg from the axis (yaw 45 deg in the unrolled frame),
    N = 60 N, gravity (0, -21.6801) N in the unrolled frame.

    Body force: (sin 45 * -21.6801, cos 45 * -21.6801) = (-15.33015, -15.33015) N;
    dx = -15.33015 * 0.04 / 0.36 = -1.70335, dy = -15.33015 * 0.04 / 0.40 = -1.53301 N.
    Flat: FL = 15 - 1.70335 - 1.53301 = 11.76364, FR = 14.82967, RL = 15.17033, RR = 18.23636.
    Four springs: + w s_x s_y, w = -47.87234: FL = -36.10870, FR = 62.70201, RL = 63.04267,
    RR = -29.63598: FL lifts. Three wheels, by statics (shift by N_FL = -36.10870 along
    s_x s_y): FL = 0, FR = 62.70201 - 36.10870 = 26.59331, RL = 26.93397,
    RR = -29.63598 + 36.10870 = 6.47273 N. Check: the sum is 60 N, and the moments are the
    flat ones: sum N_i x_i = a (FL + FR - RL - RR) = 0.09 (0 + 26.59331 - 26.93397 - 6.47273)
    = -0.61321 = F_x h = -15.33015 * 0.04, sum N_i y_i = b (FL - FR + RL - RR)
    = 0.10 (0 - 26.59331 + 26.93397 - 6.47273) = -0.61321 = F_y h.
    """
    c = s = math.sqrt(0.5)
    force = (s * -W, c * -W)
    loads = wheel_loads(R_FUSELAGE, "outside", A, B, math.pi / 4, N_SIDE, force, H, K)
    assert loads == pytest.approx((0.0, 26.59331, 26.93397, 6.47273), abs=1e-4)
    assert sum(loads) == pytest.approx(N_SIDE, abs=1e-9)
    x = (A, A, -A, -A)
    y = (B, -B, B, -B)
    assert sum(n * xi for n, xi in zip(loads, x)) == pytest.approx(force[0] * H, abs=1e-9)
    assert sum(n * yi for n, yi in zip(loads, y)) == pytest.approx(force[1] * H, abs=1e-9)
    # inside (concave) the warp's sign flips: four springs FL = 11.76364 + 47.87234 = 59.63598,
    # FR = 14.82967 - 47.87234 = -33.04267 (lifts), RL = -32.70201, RR = 66.10870; shift by
    # -33.04267: FL = 26.59331, FR = 0, RL = 0.34066, RR = 33.06603 N
    loads = wheel_loads(R_FUSELAGE, "inside", A, B, math.pi / 4, N_SIDE, force, H, K)
    assert loads == pytest.approx((26.59331, 0.0, 0.34066, 33.06603), abs=1e-4)


def test_without_load_transfer_a_45_degree_heading_rests_on_the_ridge_diagonal():
    # symmetric: FL = RR = 15 - 47.87234 < 0, both lift; FR = RL = 30 N (the chassis balances on
    # the diagonal along the ridge: any asymmetry puts it on three wheels)
    loads = wheel_loads(R_FUSELAGE, "outside", A, B, math.pi / 4, N_SIDE, (0.0, 0.0), H, K)
    assert loads == pytest.approx((0.0, 30.0, 30.0, 0.0), abs=1e-9)


def test_the_radius_at_which_the_fourth_wheel_lifts():
    # at 45 deg, N = 40 N, no transfer: |w| = N/4 at R = 2 k a b / N = 2 * 2e4 * 0.009 / 40 = 9 m
    assert lift_radius(A, B, math.pi / 4, 40.0, K) == pytest.approx(9.0)
    # at 20 deg: 9 m * sin(40 deg) = 5.785 m
    assert lift_radius(A, B, math.radians(20), 40.0, K) == pytest.approx(5.78509, abs=1e-4)
    for radius, down in ((9.0 * 1.01, 4), (9.0 * 0.99, 2)):
        loads = wheel_loads(radius, "outside", A, B, math.pi / 4, 40.0, (0.0, 0.0), H, K)
        assert sum(n > 0.0 for n in loads) == down, radius


def test_an_infinite_radius_is_the_flat_panel():
    force = (-3.0, 7.5)
    for heading in (0.0, 0.3, math.pi / 4, 2.0):
        flat = flat_loads(N_SIDE, force, A, B, H)
        assert wheel_loads(math.inf, "outside", A, B, heading, N_SIDE, force, H, K) == flat
        # and a very large one converges to it: |w| = 47.87 * 1.88 / 1e6 N
        assert wheel_loads(1e6, "outside", A, B, heading, N_SIDE, force, H, K) == \
            pytest.approx(flat, abs=1e-4)


def test_off_the_surface_no_wheel_carries_anything():
    assert wheel_loads(R_FUSELAGE, "outside", A, B, 0.3, 0.0, (1.0, 1.0), H, K) == (0.0,) * 4


def test_the_hook_is_the_pure_function_in_the_unrolled_frame():
    # horizontal axis (x): psi = yaw; vertical axis (y): psi = yaw - 90 deg
    flat = flat_loads(N_SIDE, (-2.0, 1.0), A, B, H)
    for axis_angle in (0.0, math.pi / 2):
        hook = ChassisWarp(1 / R_FUSELAGE, axis_angle, A, B, K)
        for yaw in (0.0, 0.4, 1.2, -2.5):
            assert hook(yaw, *flat) == pytest.approx(wheel_loads(
                R_FUSELAGE, "outside", A, B, yaw - axis_angle, N_SIDE, (-2.0, 1.0), H, K),
                abs=1e-12)


def test_the_skirt_gap_model_by_hand():
    # s = w_s^2 / (2 R) = 0.01 / 3.76 = 2.6596 mm on the fuselage; factor 10 / 12.6596 = 0.78992;
    # inside a 0.6 m pipe s = 8.333 mm, factor 10 / 18.333 = 0.54545
    assert sagitta(0.10, R_FUSELAGE) == pytest.approx(0.0026596, abs=1e-7)
    assert adhesion_factor(R_FUSELAGE, 0.10, 0.010) == pytest.approx(0.78992, abs=1e-5)
    assert adhesion_factor(0.6, 0.10, 0.010) == pytest.approx(0.54545, abs=1e-5)
    assert adhesion_factor(math.inf, 0.10, 0.010) == 1.0


@pytest.mark.parametrize("field, value", [("wheel_stiffness", 0.0), ("skirt_gap", -0.01),
                                          ("skirt_gap", 0.5), ("skirt_half_width", 0.0)])
def test_bad_parameters_are_named(field, value):
    with pytest.raises(ValueError, match=f"curvature.{field}"):
        CurvatureConfig(**{field: value})
    with pytest.raises(ValueError, match=f"curvature.{field}"):
        PhysicsConfig.from_dict({"curvature": {field: value}})
