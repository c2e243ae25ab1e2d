"""Locomotion physics in pymunk against hand-computed numbers (SPEC §2-3). No gymnasium."""

import math

import numpy as np
import pytest

from vortex_env.config import G, PhysicsConfig
from vortex_env.physics.adhesion import critical_force
from vortex_env.physics.surface import Surface
from vortex_env.physics.world import World

# the ideal world (no servo, contact or EDF non-idealities, fan time constant 0.1 s: the values
# these hand numbers were worked out for; tests/physics/test_fidelity.py has the others)
CFG = PhysicsConfig().ideal()
R = CFG.robot
DT = CFG.sim.control_dt


def make_world(inclination_deg: float, force: float, yaw: float = 0.0):
    w = World(CFG, Surface.from_degrees(inclination_deg))
    throttle = w.edf.throttle_for(force)
    w.reset((0.0, 0.0), yaw, throttle)
    return w, throttle


@pytest.mark.parametrize("yaw", [0.0, math.pi / 2, 1.0])
def test_wall_holds_at_1p2_critical(yaw):
    fc = critical_force(R.mass, R.mu_static, math.pi / 2)  # m g / mu_s = 36.13 N
    w, thr = make_world(90, 1.2 * fc, yaw)
    for _ in range(int(10.0 / DT)):
        w.step(0.0, 0.0, thr)
    assert math.hypot(*w.robot.position) < 1e-3  # < 1 mm over 10 s


@pytest.mark.parametrize("inclination", [45.0, 60.0, 90.0, 120.0, 135.0])
def test_the_hold_threshold_from_rest_is_the_critical_force(inclination):
    # Eq. 1: from rest the robot holds just above F_c and slides just below it, on any incline
    # and heading (the first step after a reset converges the resting friction: with pymunk's
    # default 10 solver iterations that step breaks into sliding at up to 1.4 F_c)
    fc = critical_force(R.mass, R.mu_static, math.radians(inclination))
    for yaw in (0.0, 1.0):
        for k, holds in ((1.02, True), (0.97, False)):
            w, thr = make_world(inclination, k * fc, yaw)
            for _ in range(int(3.0 / DT)):
                w.step(0.0, 0.0, thr)
            moved = math.hypot(*w.robot.position)
            assert (moved < 1e-4) == holds, (inclination, yaw, k, moved)


def test_wall_slides_at_0p8_critical():
    fc = critical_force(R.mass, R.mu_static, math.pi / 2)
    w, thr = make_world(90, 0.8 * fc)
    n = 0.8 * fc  # N = F_VA on a wall
    expected = G - R.mu_kinetic * n / R.mass  # 9.81 - 0.5 * 28.9 / 2.21 = 3.27 m/s^2
    ys = []
    for _ in range(25):
        w.step(0.0, 0.0, thr)
        ys.append(w.robot.position[1])
    t = DT * np.arange(1, 26)
    acc = -2 * np.polyfit(t[5:], np.array(ys)[5:], 2)[0]
    assert acc == pytest.approx(expected, rel=0.03)


def test_wall_with_the_fan_off_is_detached():
    w, _ = make_world(90, 0.0)  # N = F_VA + m g cos(90 deg) = 0: nothing presses it on
    w.step(0.0, 0.0, 0.0)
    assert w.normal_force == 0.0 and w.detached


def test_ceiling_zero_throttle_detaches_at_the_hand_computed_time():
    fc = critical_force(R.mass, R.mu_static, math.pi)  # m g = 21.68 N
    w, _ = make_world(180, 1.66 * fc)
    t = 0.0
    while not w.detached and t < 1.0:
        w.step(0.0, 0.0, 0.0)
        t += DT
    # F_VA decays from 1.66 m g with tau 0.1 s after the 0.03 s delay; N = F_VA - m g < 0 from
    # t = 0.03 + 0.1 ln(1.66) = 0.0807 s, i.e. within the control step that ends at 0.10 s
    edf = CFG.edf
    t_hand = edf.delay + edf.tau * math.log(1.66)
    assert t_hand == pytest.approx(0.0807, abs=1e-4)
    assert w.detached and t == pytest.approx(math.ceil(t_hand / DT) * DT)


def _floor_straight_line():
    """The robot after 1 s of both wheels at 0.06 m/s on the floor."""
    w, _ = make_world(0, 0.0)
    frac = 0.06 / R.max_wheel_speed
    for _ in range(int(1.0 / DT)):
        w.step(frac, frac, 0.0)
    return w.robot


def test_floor_straight_line_reaches_the_wheel_speed():
    assert _floor_straight_line().forward_speed() == pytest.approx(0.06, rel=0.02)


def test_floor_straight_line_keeps_its_heading():
    assert abs(_floor_straight_line().yaw) < 1e-3


def test_spin_in_place_skid_slip_ratio():
    w, _ = make_world(0, 0.0)
    frac = 0.06 / R.max_wheel_speed
    for _ in range(int(1.0 / DT)):
        w.step(-frac, frac, 0.0)
    kinematic = (0.06 - (-0.06)) / (2 * R.wheel_b)  # (v_R - v_L) / 2b = 0.6 rad/s
    ratio = w.robot.body.angular_velocity / kinematic
    expected = 1.0 / (1.0 + (R.wheel_a / R.wheel_b) ** 2)  # 1 / 1.81 = 0.552
    assert ratio == pytest.approx(expected, rel=0.05)


def _wall_world(yaw):
    """A wall world at 1.2 F_c after one step with zero command, the robot at ``yaw``."""
    fc = critical_force(R.mass, R.mu_static, math.pi / 2)
    w, thr = make_world(90, 1.2 * fc, yaw=yaw)
    w.step(0.0, 0.0, thr)
    return w


def test_wheel_loads_sum_to_the_normal_force_on_a_wall():
    w = _wall_world(math.pi / 2)  # facing up-slope
    assert sum(w.robot.wheel_loads) == pytest.approx(w.normal_force, rel=1e-9)


def test_facing_up_a_wall_the_front_wheels_lose_load_to_the_rear():
    w = _wall_world(math.pi / 2)
    loads = w.robot.wheel_loads
    # gravity -m g along body x at height h: front wheels lose m g h / (4 a) = 2.41 N each
    d = R.mass * G * R.com_height / (4 * R.wheel_a)
    assert loads[0] == pytest.approx(w.normal_force / 4 - d, rel=1e-3)
    assert loads[2] == pytest.approx(w.normal_force / 4 + d, rel=1e-3)


def test_at_a_yaw_of_one_radian_on_a_wall_the_load_moves_back_and_to_the_right():
    # yaw 1 rad: gravity (0, -m g) in the body frame is (-m g sin 1, -m g cos 1); the front
    # loses m g sin(1) h / (4 a), the left side m g cos(1) h / (4 b) (left = body +y)
    w = _wall_world(1.0)
    n4 = w.normal_force / 4
    dx = R.mass * G * math.sin(1.0) * R.com_height / (4 * R.wheel_a)
    dy = R.mass * G * math.cos(1.0) * R.com_height / (4 * R.wheel_b)
    hand = [n4 - dx - dy, n4 - dx + dy, n4 + dx - dy, n4 + dx + dy]  # FL FR RL RR
    assert list(w.robot.wheel_loads) == pytest.approx(hand, abs=1e-3)


def test_turning_on_a_wall_costs_down_slope_slip():
    """SPEC §6: a skidding turn uses the friction that holds the robot up; the prototype lost
    about 0.1 m of height per radian of in-place yaw on a vertical wall, whatever the turn rate
    (Coulomb friction is rate-independent)."""
    fc = critical_force(R.mass, R.mu_static, math.pi / 2)
    slips = []
    for frac in (0.2, 1.0):
        w, thr = make_world(90, 1.66 * fc)
        while w.robot.yaw < 0.5:
            w.step(-frac, frac, thr)
        slips.append(-w.robot.position[1] / w.robot.yaw)  # [m per rad]
    for s in slips:
        assert 0.05 < s < 0.15
    assert slips[0] == pytest.approx(slips[1], rel=0.1)


def test_edf_energy_is_power_times_time():
    # momentum theory: P = 350 W * (F / F_max)^1.5; at T = 0.64, F / F_max = 0.64^1.5 = 0.512
    # (35.84 N), so P = 350 * 0.512^1.5 = 350 * 0.366357 = 128.225 W: 128.225 J in 1 s
    w, thr = make_world(0, 35.84)
    assert thr == pytest.approx(0.64, abs=1e-6)
    for _ in range(int(round(1.0 / DT))):
        w.step(0.0, 0.0, thr)
    assert w.throttle_energy == pytest.approx(128.225, rel=1e-5)


@pytest.mark.parametrize("physics_dt", [0.005, 0.0025, 0.001])
def test_wall_slide_does_not_depend_on_the_physics_step(physics_dt):
    from vortex_env.config import replace

    cfg = replace(CFG, sim=replace(CFG.sim, physics_dt=physics_dt))
    w = World(cfg, Surface.from_degrees(90))
    fc = critical_force(R.mass, R.mu_static, math.pi / 2)
    thr = w.edf.throttle_for(0.8 * fc)
    w.reset((0.0, 0.0), 0.0, thr)
    for _ in range(int(round(0.5 / DT))):
        w.step(0.0, 0.0, thr)
    # 0.5 s at g - mu_k N / m = 3.27 m/s^2 from rest: 0.409 m down, whatever the physics step
    expected = 0.5 * (G - R.mu_kinetic * 0.8 * fc / R.mass) * 0.5**2
    assert -w.robot.position[1] == pytest.approx(expected, rel=0.03)


def test_servo_first_order_lag_per_physics_step():
    """SPEC §1: the servo speed follows its command with a first-order lag, tau = 0.03 s.

    Robot.pre_step integrates it exactly at every physics step, v += (cmd - v)(1 - exp(-dt/tau)),
    so after the n = T_s / dt = 4 sub-steps of one control step from rest
    v = cmd (1 - exp(-dt/tau)^n) = cmd (1 - exp(-T_s / tau)):
    0.18 (1 - exp(-0.02 / 0.03)) = 0.087585 m/s, the continuous lag sampled at T_s."""
    assert (R.servo_tau, R.max_wheel_speed, DT) == (0.03, 0.18, 0.02)  # SPEC §1
    # 20 N of adhesion on the floor: N = 20 + 21.68 N, so static traction mu_s N / m = 11.3
    # m/s^2, above the servo's steepest acceleration 0.18 / 0.03 = 6 m/s^2: the wheels do not
    # slip and the chassis moves at the servo speed
    w, thr = make_world(0, 20.0)
    w.step(1.0, 1.0, thr)
    v1 = 0.18 * (1 - math.exp(-0.02 / 0.03))
    assert v1 == pytest.approx(0.087585, abs=1e-6)
    assert w.robot.v_left == pytest.approx(v1, rel=1e-9)
    assert w.robot.v_right == pytest.approx(v1, rel=1e-9)
    assert w.robot.forward_speed() == pytest.approx(v1, rel=1e-3)
    # the next control step: 0.18 (1 - exp(-0.04 / 0.03)) = 0.132553 m/s
    w.step(1.0, 1.0, thr)
    assert w.robot.v_left == pytest.approx(0.132553, abs=1e-6)
    # command 0: the speed decays by exp(-0.02 / 0.03) = 0.5134 per control step
    w.step(0.0, 0.0, thr)
    assert w.robot.v_left == pytest.approx(0.132553 * math.exp(-0.02 / 0.03), rel=1e-5)


def test_wheel_lift_from_load_transfer_by_hand():
    """SPEC §2: each wheel carries N/4 plus the load transfer of in-plane forces at height h:
    a body-frame force (F_x, F_y) moves F_x h / (4a) onto each front wheel (off each rear one)
    and F_y h / (4b) onto each left wheel. A wheel with N_i <= 0 has lifted (no friction)."""
    w, _ = make_world(0, 0.0)
    robot = w.robot  # yaw 0: body frame = world frame
    robot.pre_step(4.0, (-30.0, 0.0))
    # N/4 = 1 N; dx = -30 * 0.04 / (4 * 0.09) = -1.2 / 0.36 = -3.333 N on each front wheel
    dx = 30.0 * 0.04 / 0.36
    assert robot.wheel_loads == pytest.approx([1 - dx, 1 - dx, 1 + dx, 1 + dx], abs=1e-12)
    assert robot.wheel_loads[0] == pytest.approx(-2.3333, abs=1e-4)  # FL FR RL RR
    assert robot.lifted == [True, True, False, False] and robot.n_lifted == 2
    assert not robot.detached  # N = 4 N > 0: still on the surface
    # lifted wheels get no friction; the rear ones at rest their static limit mu_s N_i
    # = 0.6 * 4.333 = 2.6 N (the negative loads are not moved onto them)
    assert robot._max_force == pytest.approx([0.0, 0.0, 2.6, 2.6], abs=1e-12)
    # yaw pi/2: the world force (-30, 0) is (0, +30) in the body frame (x forward, y left):
    # dy = 30 * 0.04 / (4 * 0.10) = 3 N onto each left wheel, off each right one
    w, _ = make_world(0, 0.0, yaw=math.pi / 2)
    w.robot.pre_step(4.0, (-30.0, 0.0))
    assert w.robot.wheel_loads == pytest.approx([4.0, -2.0, 4.0, -2.0], abs=1e-12)
    assert w.robot.lifted == [False, True, False, True]
    # no normal force: off the surface, every wheel unloaded
    w.robot.pre_step(0.0, (-30.0, 0.0))
    assert w.robot.detached and w.robot.wheel_loads == [0.0] * 4 and w.robot.n_lifted == 4
