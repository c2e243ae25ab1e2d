"""The fidelity model's non-idealities, each against a value worked out by hand.

Sensors (latency, vibration, the tether's load cell), servos (quantum, dead band, gains,
torque-speed line), contact (creep, the friction field), the EDF (spin-up, ripple), inertial load
transfer and the sliding margin.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vortex_env.config import (
    ContactConfig,
    EDFConfig,
    G,
    PhysicsConfig,
    RobotConfig,
    SensorConfig,
    ServoConfig,
    replace,
)
from vortex_env.physics.adhesion import EDF, sliding_margin
from vortex_env.physics.friction_field import FrictionField
from vortex_env.physics.sensors import Sensors
from vortex_env.physics.surface import Surface
from vortex_env.physics.world import World

QUIET = SensorConfig(position_sigma=0.0, yaw_sigma=0.0, gyro_sigma=0.0, imu_sigma=0.0,
                     load_cell_sigma=0.0, imu_vibration=0.0, gyro_vibration=0.0,
                     load_cell_vibration=0.0, tether_sigma=0.0, tether_bias=0.0)


# --------------------------------------------------------------------------- sensors
def _latency_readings() -> list[float]:
    """The x readings of the poses x_k = k mm, k = 0..5, with 30 ms of latency at T_s = 20 ms."""
    s = Sensors(replace(QUIET, mocap_latency=0.03), RobotConfig(), np.random.default_rng(0),
                control_dt=0.02)
    return [s.read(0.001 * k, 0.0, 0.0, 0.0, math.pi, 30.0, G).x for k in range(6)]


def test_mocap_latency_reads_the_first_pose_until_the_delay_line_fills():
    assert _latency_readings()[0] == 0.0


def test_mocap_latency_is_a_delay_of_one_and_a_half_periods():
    """30 ms at T_s = 20 ms: the reading is the mean of the poses 1 and 2 periods ago; the
    position x_k = k mm then reads (k - 1.5) mm (once the buffer holds 3 poses)."""
    got = _latency_readings()
    for k in range(2, 6):
        assert got[k] == pytest.approx(0.001 * (k - 1.5), abs=1e-15)


def test_whole_period_latency_returns_the_pose_that_many_periods_ago():
    s = Sensors(replace(QUIET, mocap_latency=0.04), RobotConfig(), np.random.default_rng(0),
                control_dt=0.02)
    got = [s.read(0.0, 0.002 * k, 0.01 * k, 0.0, math.pi, 30.0, G) for k in range(5)]
    assert (got[4].y, got[4].yaw) == pytest.approx((0.002 * 2, 0.01 * 2), abs=1e-15)


def test_default_noise_levels_measured_from_readings():
    """The calibrated defaults, measured: position sigma per axis and the load cells' white
    noise plus vibration (on the ceiling at throttle 0.64: sqrt(0.4^2 + (0.64 * 0.5)^2) =
    0.512 N)."""
    cfg = SensorConfig()
    s = Sensors(cfg, RobotConfig(), np.random.default_rng(5), control_dt=0.02)
    r = [s.read(0.1, -0.2, 0.4, 0.0, math.pi, 36.0, G, 0.64) for _ in range(6000)]
    xs = np.array([v.x for v in r])
    f_s = np.array([v.load_cells for v in r])
    assert np.std(xs) == pytest.approx(cfg.position_sigma, rel=0.08)
    want = math.hypot(cfg.load_cell_sigma, 0.64 * cfg.load_cell_vibration)
    assert np.std(f_s) == pytest.approx(want, rel=0.08)


def _vibration_errors() -> np.ndarray:
    """Roll errors [rad] of 20000 IMU reads at throttle 0.5 with 0.02 rad of vibration at full
    throttle and a 0.02 s correlation time (true roll pi)."""
    cfg = replace(QUIET, imu_vibration=0.02, vibration_tau=0.02)
    s = Sensors(cfg, RobotConfig(), np.random.default_rng(2), control_dt=0.02)
    phi = np.array([s.read(0.0, 0.0, 0.0, 0.0, math.pi, 30.0, G, 0.5).phi for _ in range(20000)])
    return np.remainder(phi - math.pi + math.pi, 2 * math.pi) - math.pi


def test_vibration_scales_with_throttle():
    """0.02 rad at full throttle, read at throttle 0.5: std 0.01 rad."""
    assert np.std(_vibration_errors()) == pytest.approx(0.01, rel=0.08)


def test_vibration_has_its_correlation_time():
    """Lag-one autocorrelation exp(-T_s / tau) = exp(-0.02 / 0.02) = 0.368."""
    err = _vibration_errors()
    assert np.corrcoef(err[:-1], err[1:])[0, 1] == pytest.approx(math.exp(-1.0), abs=0.03)


def test_no_vibration_at_zero_throttle():
    cfg = replace(QUIET, imu_vibration=0.02, vibration_tau=0.02)
    still = Sensors(cfg, RobotConfig(), np.random.default_rng(2), control_dt=0.02)
    assert abs(still.read(0.0, 0.0, 0.0, 0.0, math.pi, 30.0, G, 0.0).phi) == pytest.approx(math.pi)


def _tether_sensors(**kw) -> Sensors:
    cfg = replace(QUIET, tether_sigma=0.05, tether_bias=0.2)
    return Sensors(cfg, RobotConfig(), np.random.default_rng(9), control_dt=0.02, **kw)


def test_tether_load_cell_bias_is_drawn_within_its_bound():
    bx, by = _tether_sensors().tether_bias
    assert abs(bx) <= 0.2 and abs(by) <= 0.2 and (bx, by) != (0.0, 0.0)


def test_tether_load_cell_reads_zero_without_a_cable():
    assert _tether_sensors().tether_reading(3.0, -1.0, 0.7, present=False) == (0.0, 0.0)


def test_tether_load_cell_mean_is_the_body_frame_pull_plus_bias():
    s = _tether_sensors()
    bx, by = s.tether_bias
    # yaw pi/2: body x is world y, body y is world -x
    reads = np.array([s.tether_reading(3.0, -1.0, math.pi / 2) for _ in range(8000)])
    assert reads.mean(axis=0) == pytest.approx((3.0 - by, -1.0 + bx),
                                               abs=4 * 0.05 / math.sqrt(8000))


def test_tether_load_cell_noise_has_its_standard_deviation():
    s = _tether_sensors()
    reads = np.array([s.tether_reading(3.0, -1.0, math.pi / 2) for _ in range(8000)])
    assert reads.std(axis=0) == pytest.approx((0.05, 0.05), rel=0.08)


def test_tether_load_cell_without_noise_reads_the_true_pull():
    off = _tether_sensors(enabled=False)
    assert off.tether_reading(3.0, -1.0, 0.7) == (3.0, -1.0)


# --------------------------------------------------------------------------- servos
def _world(physics: PhysicsConfig, alpha: float = 0.0, rng=None) -> World:
    w = World(physics, Surface(alpha, G), rng=rng, panel=(-5.0, -5.0, 5.0, 5.0))
    w.reset((0.0, 0.0), 0.0, 0.64)
    return w


def _servo_targets() -> list[float]:
    """The servo targets FL FR RL RR for the command (0.123, 0.01) with a 0.72 mm/s quantum
    and a 2 mm/s dead band (no gain mismatch, no torque limit)."""
    servo = ServoConfig(speed_quantum=0.00072, dead_band=0.002, gain_mismatch=0.0,
                        stall_torque=math.inf)
    w = _world(PhysicsConfig(servo=servo))
    w.robot.command(0.123, 0.01)
    return w.robot.targets


def test_servo_sends_the_speed_rounded_to_its_quantum():
    """Quantum 0.72 mm/s: 0.123 of 0.18 m/s = 22.14 mm/s is 30.75 units, sent as 31 units =
    22.32 mm/s."""
    t = _servo_targets()
    assert [t[0], t[2]] == pytest.approx([0.02232, 0.02232], abs=1e-12)


def test_servo_sends_zero_for_a_rounded_speed_inside_its_dead_band():
    """Dead band 2 mm/s: 0.01 of 0.18 = 1.8 mm/s = 2.5 units, rounded to 2 units = 1.44 mm/s,
    inside the band: 0."""
    t = _servo_targets()
    assert [t[1], t[3]] == pytest.approx([0.0, 0.0], abs=1e-12)


def test_wheel_gains_multiply_each_wheels_target():
    rng = np.random.default_rng(3)
    servo = ServoConfig(speed_quantum=0.0, dead_band=0.0, gain_mismatch=0.02)
    w = _world(PhysicsConfig(servo=servo), rng=rng)
    gains = w.robot.wheel_gains
    assert all(0.98 <= g <= 1.02 for g in gains) and len(set(gains)) == 4
    w.robot.command(0.5, -0.5)
    assert w.robot.targets == pytest.approx([0.09 * gains[0], -0.09 * gains[1],
                                             0.09 * gains[2], -0.09 * gains[3]], rel=1e-12)


def test_torque_speed_line_slows_a_robot_climbing_a_wall():
    """Full command straight up a vertical wall: each wheel carries a quarter of the weight,
    21.68 / 4 = 5.42 N, a torque of 5.42 * 0.03 = 0.163 N m, so the servo's speed is limited
    to 0.192 (1 - 0.163 / 1.4) = 0.1697 m/s, below the commanded 0.18 m/s."""
    servo = ServoConfig(speed_quantum=0.0, dead_band=0.0, gain_mismatch=0.0, stall_torque=1.4,
                        no_load_speed=0.192)
    physics = PhysicsConfig(servo=servo, contact=ContactConfig.off())
    w = World(physics, Surface(math.pi / 2, G))
    w.reset((0.0, 0.0), math.pi / 2, 0.9)  # facing up-slope, F_VA = 70 * 0.9^1.5 = 59.8 N
    for _ in range(50):
        w.step(1.0, 1.0, 0.9)
    y0 = w.robot.position[1]
    for _ in range(50):
        w.step(1.0, 1.0, 0.9)
    speed = (w.robot.position[1] - y0) / 1.0
    torque = 2.21 * G / 4 * 0.03
    assert speed == pytest.approx(0.192 * (1 - torque / 1.4), rel=0.01)
    assert speed < 0.175


# --------------------------------------------------------------------------- contact
def test_creep_crabs_a_robot_driving_across_a_wall_down_slope():
    """Across a vertical wall at 0.06 m/s with F_VA = 70 * 0.8^1.5 = 50.09 N (N = 50.09 N):
    slip angle m g / (C N) = 21.68 / (20 * 50.09) = 0.02164 rad, so it drifts down at
    0.06 * 0.02164 = 1.30 mm/s: 3.90 mm in 3 s. Without creep it does not drift."""
    drops = {}
    for stiffness in (20.0, math.inf):
        physics = PhysicsConfig(servo=ServoConfig.off(),
                                contact=ContactConfig(cornering_stiffness=stiffness,
                                                      mu_variation=0.0))
        w = World(physics, Surface(math.pi / 2, G))
        w.reset((0.0, 0.0), 0.0, 0.8)  # facing along +x: across the wall
        for _ in range(25):
            w.step(1 / 3, 1 / 3, 0.8)  # 0.06 m/s
        y0 = w.robot.position[1]
        for _ in range(150):  # 3 s
            w.step(1 / 3, 1 / 3, 0.8)
        drops[stiffness] = y0 - w.robot.position[1]
    assert drops[20.0] == pytest.approx(0.06 * 2.21 * G / (20 * 70 * 0.8**1.5) * 3.0, rel=0.1)
    assert abs(drops[math.inf]) < 2e-4


def _friction_field(seed: int = 11) -> FrictionField:
    return FrictionField(0.03, 0.2, (0.0, 0.0, 3.0, 2.0), np.random.default_rng(seed))


def test_friction_field_has_unit_variance():
    pts = np.random.default_rng(0).uniform((0, 0), (30.0, 20.0), (20000, 2))
    assert np.std(_friction_field().unit_field(pts[:, 0], pts[:, 1])) == pytest.approx(1.0,
                                                                                       rel=0.1)


@pytest.mark.parametrize("x, y", [(0.0, 0.0), (1.24, 0.5), (2.98, 1.96), (-7.0, 31.0)])
def test_friction_field_holds_one_plus_variation_times_the_field_at_its_grid_points(x, y):
    # cell 0.02 m from the corner (0, 0); beyond the panel too
    f = _friction_field()
    assert f.at(x, y) == pytest.approx(1.0 + 0.03 * float(f.unit_field(x, y)), abs=1e-12)


def test_friction_field_reads_the_nearest_grid_point():
    f = _friction_field()
    assert f.at(1.2449, 0.5049) == f.at(1.24, 0.5)


def test_friction_field_is_seeded():
    assert _friction_field().at(1.1, 0.7) == _friction_field().at(1.1, 0.7)


# --------------------------------------------------------------------------- EDF
def test_spin_up_from_rest_follows_delay_and_lag():
    """From rest at constant throttle 0.64 (steady 35.84 N): after the 30 ms delay and one
    time constant tau = 0.1 s, exactly 1 - 1/e = 63.2 % of it: 22.655 N."""
    edf = EDF(EDFConfig(tau=0.1, delay=0.03), 0.005)
    edf.reset(0.0)
    n = int(round((0.03 + 0.1) / 0.005))
    for _ in range(n):
        f = edf.step(0.64)
    assert f == pytest.approx(35.84 * (1 - math.exp(-1.0)), rel=1e-9)


def test_held_robot_does_not_move_while_the_fan_spins_up():
    """On the ceiling the fan starts at rest (the robot would fall) and the robot is held for
    spinup_hold = 1.5 s = 75 control periods, whatever the wheels are told."""
    physics = PhysicsConfig(edf=EDFConfig(spinup_hold=1.5))
    w = World(physics, Surface(math.pi, G))
    w.reset((0.2, 0.1), 0.3, 0.0)
    w.hold(1.5)
    assert w.held_steps == 75
    for _ in range(75):
        assert w.held
        w.step(1.0, -1.0, 0.7)
    assert not w.held and w.robot.position == (0.2, 0.1) and w.robot.yaw == 0.3
    assert w.edf.force > 30.0 and w.time == pytest.approx(1.5)


def test_thrust_ripple_has_its_relative_size():
    physics = PhysicsConfig(edf=EDFConfig(ripple=0.01, ripple_tau=0.05))
    w = World(physics, Surface(0.0, G), rng=np.random.default_rng(4))
    w.reset((0.0, 0.0), 0.0, 0.64)
    ratios = []
    for _ in range(4000):
        w.step(0.0, 0.0, 0.64)
        ratios.append(w.edf.force / w.edf.lagged - 1.0)
    assert np.std(ratios) == pytest.approx(0.01, rel=0.12)


# --------------------------------------------------------------------------- load transfer
def test_inertial_load_transfer_unloads_the_front_wheels_when_accelerating():
    """Floor, N = 40 N; over one 20 ms control period the chassis' speed rises by 0.01 m/s:
    a = 0.5 m/s^2, -m a = -1.105 N, through the pitch lag sampled at the control period
    (1 - exp(-0.02 / 0.02) = 0.6321): -0.6985 N at h = 0.04 m, so each front wheel loses
    0.6985 * 0.04 / (4 * 0.09) = 0.0776 N and each rear wheel gains it."""
    w = World(PhysicsConfig(), Surface(0.0, G))
    w.reset((0.0, 0.0), 0.0, 0.64)
    robot = w.robot
    robot.control_update()
    robot.pre_step(40.0, (0.0, 0.0))
    assert robot.wheel_loads == pytest.approx([10.0] * 4)
    robot.body.velocity = (0.01, 0.0)
    robot.control_update()
    robot.pre_step(40.0, (0.0, 0.0))
    d = 2.21 * 0.5 * (1 - math.exp(-1.0)) * 0.04 / 0.36
    assert robot.wheel_loads == pytest.approx([10 - d, 10 - d, 10 + d, 10 + d], abs=1e-9)
    assert d == pytest.approx(0.0776, abs=1e-4)


# --------------------------------------------------------------------------- sliding margin
def test_sliding_margin_hand_values():
    """30 deg: F_c = 0 (Eq. 1 is negative), N = m g cos 30 = 18.776 N, mu_k N = 9.388 N
    against m g sin 30 = 10.840 N: -1.452 N. Vertical wall: F_ref = 1.66 m g / 0.6 = 59.98 N,
    0.5 * 59.98 - 21.68 = 8.31 N."""
    mg = 2.21 * G
    assert sliding_margin(2.21, 0.6, 0.5, math.radians(30), 0.66) == pytest.approx(
        0.5 * mg * math.cos(math.radians(30)) - mg * 0.5, abs=1e-9)
    assert sliding_margin(2.21, 0.6, 0.5, math.radians(30), 0.66) == pytest.approx(-1.452,
                                                                                    abs=1e-3)
    assert sliding_margin(2.21, 0.6, 0.5, math.pi / 2, 0.66) == pytest.approx(
        0.5 * 1.66 * mg / 0.6 - mg, abs=1e-9)
    # one standard deviation of sliding friction over a 3 % field at 45 deg, K = 0.66:
    # 0.03 * 0.5 * (F_ref 16.965 + m g cos 45 15.330) = 0.484 N
    from vortex_env.physics.adhesion import sliding_friction_sigma

    assert sliding_friction_sigma(2.21, 0.6, 0.5, math.pi / 4, 0.66, 0.03, G) == pytest.approx(
        0.03 * 0.5 * (16.965 + 15.330), abs=2e-3)


def test_the_default_compensator_gain_hand_values():
    """K = (m g sin a / (mu_k (1 - 3 s)) - m g cos a) / F_c - 1, within [0.66, 1] (m g =
    21.68 N, mu 0.6 / 0.5, s = 0.03). 45 deg: F_c = 21.68 * 0.7071 * (1/0.6 - 1) = 10.220 N,
    (15.330 / 0.455 - 15.330) / 10.220 - 1 = 0.797. 40 deg: F_c = 6.62 N, 1.118: capped at 1;
    with a uniform surface (s = 0) (13.94 / 0.5 - 16.61) / 6.62 - 1 = 0.701. 30 deg: F_c = 0,
    F_ref = 0 whatever K: 0.66. 90 deg: the paper's K keeps 8.31 N, above 3 s mu_k F_ref =
    2.70 N: 0.66."""
    from vortex_env.physics.adhesion import compensator_gain

    def k(deg, s=0.03):
        return compensator_gain(2.21, 0.6, 0.5, math.radians(deg), s, G)

    assert k(45) == pytest.approx(0.797, abs=1e-3)
    assert sliding_margin(2.21, 0.6, 0.5, math.radians(45), k(45)) == pytest.approx(
        3 * 0.03 * 0.5 * (18.362 + 15.330), abs=2e-3)  # exactly 3 sigma in hand
    assert k(40) == 1.0
    assert k(40, 0.0) == pytest.approx(0.701, abs=1e-3)
    assert k(30) == 0.66 and k(90) == 0.66 and k(135) == 0.66 and k(180) == 0.66
    assert k(0) == 0.66


def test_a_slope_where_turns_slide_warns():
    import gymnasium as gym

    # F_c = 0 at 30 deg: F_ref is 0 for any K, and the warning says so
    with pytest.warns(UserWarning, match="inclination_deg=30 with k_comp=0.66.*no k_comp helps"):
        gym.make("vortex_env:VortexSawtooth-v0", inclination_deg=30.0).close()


def test_a_slope_where_no_k_helps_says_so():
    """33 deg: F_c = 21.68 (sin 33 / 0.6 - cos 33) = 1.496 N; at K = 1 (the default there, the
    largest) F_ref = 2.99 N and the margin 0.5 (2.99 + 18.18) - 11.81 = -1.22 N: raising K is
    no remedy, and the warning says so."""
    import gymnasium as gym

    with pytest.warns(UserWarning, match=r"k_comp=1: .* no k_comp helps \(k_comp=1, the "
                                         r"largest, leaves -1.22 N\)"):
        env = gym.make("vortex_env:VortexSawtooth-v0", inclination_deg=33.0)
    assert env.unwrapped.k_comp == 1.0
    env.close()


def test_a_slope_with_a_thin_sliding_margin_warns():
    import gymnasium as gym

    # 45 deg: a margin of 0.82 N, under two standard deviations of the 3 % friction field,
    # 2 * 0.03 * mu_k N = 0.06 * 0.5 * (16.93 + 15.33) = 0.97 N: a thin-margin warning
    with pytest.warns(UserWarning, match=r"holds only 0.82 N .* \(0.97 N"):
        gym.make("vortex_env:VortexSawtooth-v0", inclination_deg=45.0, k_comp=0.66).close()
    # the default K there (0.797) keeps 3 standard deviations: no warning
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = gym.make("vortex_env:VortexSawtooth-v0", inclination_deg=45.0)
    assert env.unwrapped.k_comp == pytest.approx(0.797, abs=1e-3)
    env.close()


def test_a_pipe_whose_lowest_line_has_a_thin_margin_warns():
    import gymnasium as gym

    # a pipe's lowest line (42.6 deg) at K = 0.66, though its area's centre (45 deg) is fine
    with pytest.warns(UserWarning,
                      match=r"local inclination 42.6\d deg on the path .* only 0.36 N"):
        gym.make("vortex_env:VortexSawtooth-v0", scenario="pipe-sawtooth", k_comp=0.66).close()


@pytest.mark.parametrize("kw", [{"inclination_deg": 90.0},
                                {"scenario": "pipe-sawtooth"}])  # K = 1
def test_a_wall_or_a_pipe_at_the_default_compensation_does_not_warn(kw):
    import warnings

    import gymnasium as gym

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gym.make("vortex_env:VortexSawtooth-v0", **kw).close()


# --------------------------------------------------------------------------- fidelity switch
def test_ideal_switches_every_non_ideality_off():
    cal = PhysicsConfig()
    ideal = cal.ideal()
    assert ideal.sensors.mocap_latency == 0.0 and not ideal.sensors.vibrates
    assert (ideal.sensors.tether_sigma, ideal.sensors.tether_bias) == (0.0, 0.0)
    assert (ideal.edf.ripple, ideal.edf.spinup_hold) == (0.0, 0.0)
    assert ideal.servo == ServoConfig.off() and ideal.contact == ContactConfig.off()
    assert not ideal.robot.inertial_load_transfer
    assert cal.edf.spinup_hold > 0 and cal.sensors.mocap_latency > 0


def test_ideal_restores_the_first_models_values_of_what_the_calibration_changed():
    ideal = PhysicsConfig().ideal()
    assert (ideal.sensors.position_sigma, ideal.sensors.yaw_sigma) == (0.0005, 0.002)
    assert ideal.edf.tau == 0.1 and ideal.adhesion_control.feedforward


def test_ideal_keeps_the_rest_of_the_calibrated_model():
    cal = PhysicsConfig()
    ideal = cal.ideal()
    # the fan's curve, the masses, friction, the load cells' white noise
    assert (ideal.edf.f_max, ideal.robot.mass, ideal.robot.mu_static) == (70.0, 2.21, 0.6)
    assert ideal.sensors.load_cell_sigma == cal.sensors.load_cell_sigma


def test_fidelity_ideal_reaches_the_env():
    import gymnasium as gym

    env = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal")
    env.reset(seed=0)
    assert not env.unwrapped.world.held and env.unwrapped.physics_cfg.sensors.mocap_latency == 0
    env.close()


def test_the_calibrated_env_starts_with_the_spin_up_hold():
    import gymnasium as gym

    env = gym.make("vortex_env:VortexSawtooth-v0")
    env.reset(seed=0)
    assert env.unwrapped.world.held
    env.close()


def test_an_unknown_fidelity_is_an_error_naming_it():
    import gymnasium as gym

    with pytest.raises(ValueError, match="fidelity='real'"):
        gym.make("vortex_env:VortexSawtooth-v0", fidelity="real")
