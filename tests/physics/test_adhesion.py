"""Adhesion model against hand-computed numbers (SPEC §2)."""

import math

import numpy as np
import pytest

from vortex_env.config import EDFConfig, G, RobotConfig, SimConfig
from vortex_env.physics.adhesion import (
    EDF,
    critical_force,
    critical_force_imu,
    g2_calibration,
    load_cell_reading,
    reference_force,
)
from vortex_env.physics.surface import Surface, imu_angles, inclination_from_imu

M, MU = 2.21, 0.6


def test_critical_force_ceiling_is_weight_whatever_mu():
    for mu in (0.3, 0.6, 1.2):
        assert critical_force(M, mu, math.pi) == pytest.approx(M * G, abs=1e-9)  # 21.68 N


def test_critical_force_on_a_wall_is_weight_over_mu():
    assert critical_force(M, MU, math.pi / 2) == pytest.approx(M * G / MU, rel=1e-12)  # 36.13 N


def test_critical_force_on_the_floor_is_zero():
    assert critical_force(M, MU, 0.0) == 0.0


def test_critical_force_is_clamped_to_zero_where_friction_holds_alone():
    # 30 deg: (m g / mu) sin 30 - m g cos 30 = 18.07 - 18.78 < 0 -> clamped to 0 (Eq. 2)
    assert critical_force(M, MU, math.radians(30)) == 0.0


def test_eq1_in_imu_angles_equals_alpha_form():
    rng = np.random.default_rng(0)
    for _ in range(200):
        phi, theta = rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi / 2, math.pi / 2)
        alpha = inclination_from_imu(phi, theta)
        assert critical_force_imu(M, MU, phi, theta) == pytest.approx(
            critical_force(M, MU, alpha), abs=1e-9
        )


def test_imu_angles_satisfy_spec_identities():
    rng = np.random.default_rng(1)
    for _ in range(200):
        alpha, psi = rng.uniform(0, math.pi), rng.uniform(-math.pi, math.pi)
        phi, theta = imu_angles(alpha, psi)
        assert math.cos(phi) * math.cos(theta) == pytest.approx(math.cos(alpha), abs=1e-12)
        s = math.sqrt(math.sin(phi) ** 2 + math.cos(phi) ** 2 * math.sin(theta) ** 2)
        assert s == pytest.approx(math.sin(alpha), abs=1e-12)


def test_reference_force_paper_ceiling():
    # K = 0.66 on the ceiling: 21.68 N * 1.66 = 35.99 N, the paper's F_ref ~ 36 N
    assert reference_force(critical_force(M, MU, math.pi), 0.66) == pytest.approx(35.99, abs=0.01)


def test_surface_gravity_split():
    s = Surface.from_degrees(90)
    assert s.g_inplane == pytest.approx(G) and s.g_normal == pytest.approx(0.0, abs=1e-12)
    s = Surface.from_degrees(180)
    assert s.g_inplane == pytest.approx(0.0, abs=1e-12) and s.g_normal == pytest.approx(-G)
    s = Surface.from_degrees(45)
    assert s.gravity_vector == pytest.approx((0.0, -G / math.sqrt(2)))
    with pytest.raises(ValueError, match="inclination_deg"):
        Surface.from_degrees(181)


def test_edf_step_response_delay_plus_tau():
    cfg, dt = EDFConfig(), SimConfig().physics_dt
    edf = EDF(cfg, dt)
    final = cfg.f_max * 0.64**cfg.exponent  # 70 * 0.512 = 35.84 N
    assert final == pytest.approx(35.84, abs=0.01)
    t, forces = 0.0, []
    while t < 1.0:
        forces.append(edf.step(0.64))
        t += dt
    times = dt * np.arange(1, len(forces) + 1)
    t63 = times[np.argmax(np.array(forces) >= (1 - math.exp(-1)) * final)]
    assert t63 == pytest.approx(cfg.delay + cfg.tau, rel=0.10)  # 0.13 s
    # by hand, every sample: nothing for the 0.03 s delay, then F (1 - exp(-(t - delay) / tau))
    hand = np.where(times > cfg.delay + 1e-12,
                    final * (1 - np.exp(-(times - cfg.delay) / cfg.tau)), 0.0)
    assert np.array(forces) == pytest.approx(hand, abs=1e-9)
    assert forces[-1] == pytest.approx(final, rel=1e-3)
    edf.step(1.7)  # saturates
    assert edf.throttle == 1.0


def test_g2_recovers_adhesion_within_noise():
    rng = np.random.default_rng(2)
    sigma, m_edf = 0.4, RobotConfig().edf_mass
    for alpha in (0.0, math.pi / 2, math.pi):
        phi, theta = imu_angles(alpha, 0.3)
        f_va = 36.0
        f_s = load_cell_reading(f_va, m_edf, phi, theta, noise=rng.normal(0, sigma))
        assert abs(g2_calibration(f_s, m_edf, phi, theta) - f_va) < 3 * sigma
    # on the floor the EDF's own weight (0.4 kg * g = 3.92 N) adds to the reading
    assert load_cell_reading(10.0, m_edf, 0.0, 0.0) == pytest.approx(10.0 + 0.4 * G)


def test_sensor_reading_is_the_composition_of_the_documented_functions():
    """Sensors.read inlines imu_angles, load_cell_reading and g2_calibration: bit for bit."""
    from vortex_env.config import SensorConfig
    from vortex_env.physics.sensors import Sensors

    # the white-noise core: no latency, no vibration, no tether cell (test_fidelity.py has them)
    white = SensorConfig(mocap_latency=0.0, imu_vibration=0.0, gyro_vibration=0.0,
                         load_cell_vibration=0.0, tether_bias=0.0)
    robot = RobotConfig()
    for enabled in (False, True):
        sensors = Sensors(white, robot, np.random.default_rng(4), enabled=enabled)
        twin = np.random.default_rng(4)
        sigma = sensors.sigma.tolist()
        for alpha in (0.0, 0.7, math.pi / 2, 2.0, math.pi):
            for yaw in (-7.0, -1.2, 0.0, 0.4, 3.1, 12.5):
                r = sensors.read(0.1, -0.2, yaw, 0.05, alpha, 36.5, G)
                n = ([float(v) * s for v, s in zip(twin.standard_normal(7).tolist(), sigma)]
                     if enabled else [0.0] * 7)
                phi, theta = imu_angles(alpha, yaw)
                phi, theta = phi + n[4], theta + n[5]
                f_s = load_cell_reading(36.5, robot.edf_mass, phi - n[4], theta - n[5], n[6], G)
                assert (r.phi, r.theta, r.load_cells) == (phi, theta, f_s)
                assert r.f_va == g2_calibration(f_s, robot.edf_mass, phi, theta, G)
                assert (r.cos_phi, r.cos_theta) == (math.cos(phi), math.cos(theta))
                assert r.yaw == math.remainder(yaw + n[2], 2 * math.pi)
                assert (r.x, r.y, r.yaw_rate) == (0.1 + n[0], -0.2 + n[1], 0.05 + n[3])


M_EDF = 0.40  # m' (SPEC §1 table): the hand numbers below use it


def test_the_edf_mass_is_the_spec_value():
    assert RobotConfig().edf_mass == M_EDF


def test_the_load_cells_read_f_va_plus_the_edfs_weight_along_the_normal():
    """SPEC §2: F_S = F_VA + m' g cos(phi) cos(theta). The IMU angles enter only through
    cos(phi) cos(theta) = cos(alpha) (SPEC §1), so the EDF's own weight adds m' g cos(alpha) to
    the reading whatever the yaw."""
    # ceiling, yaw 0.3: cos(alpha) = -1, the EDF hangs off the load cells:
    # 10 - 0.4 * 9.81 = 10 - 3.924 = 6.076 N
    ceiling = imu_angles(math.pi, 0.3)
    assert load_cell_reading(10.0, M_EDF, *ceiling) == pytest.approx(6.076, abs=1e-9)
    # vertical wall: cos(alpha) = 0, the reading is F_VA itself
    assert load_cell_reading(10.0, M_EDF, *imu_angles(math.pi / 2, 0.3)) == pytest.approx(
        10.0, abs=1e-9)
    # 60 deg, yaw -1: cos(alpha) = 0.5: 10 + 0.4 * 9.81 * 0.5 = 11.962 N
    assert load_cell_reading(10.0, M_EDF, *imu_angles(math.radians(60), -1.0)) == pytest.approx(
        11.962, abs=1e-9)


def test_g2_subtracts_the_edfs_weight_along_the_normal():
    # G2 on the ceiling reading gives F_VA back: 6.076 + 3.924 = 10 N
    assert g2_calibration(6.076, M_EDF, *imu_angles(math.pi, 0.3)) == pytest.approx(10.0,
                                                                                   abs=1e-9)


def test_load_cell_noise_passes_straight_through_the_reading():
    # +0.5 N of noise on the ceiling's 6.076 N -> 6.576 N
    assert load_cell_reading(10.0, M_EDF, *imu_angles(math.pi, 0.3), noise=0.5) == pytest.approx(
        6.576, abs=1e-9)


def test_sensor_noise_sizes_are_the_spec_values():
    """The calibrated position noise sigma = 0.3 mm (identified on Fig. 7) and the load cells'
    white noise sigma = 0.4 N (SPEC §1); at zero throttle the EDF's vibration is 0."""
    from vortex_env.config import SensorConfig
    from vortex_env.physics.sensors import Sensors

    cfg = SensorConfig()  # the documented defaults
    sensors = Sensors(cfg, RobotConfig(), np.random.default_rng(5), enabled=True)
    n = 4000
    x0, y0, f_va = 0.1, -0.2, 36.0
    readings = [sensors.read(x0, y0, 0.4, 0.0, math.pi, f_va, G) for _ in range(n)]
    xs = np.array([r.x for r in readings])
    ys = np.array([r.y for r in readings])
    f_s = np.array([r.load_cells for r in readings])
    g2 = np.array([r.f_va for r in readings])
    # the standard deviation of n normal draws has a relative standard error 1/sqrt(2n) = 1.1 %
    # at n = 4000: rel 0.1 is ~9 standard errors, and still tells 0.5 mm from 0.4 or 0.6 mm
    for s in (xs, ys):
        assert np.std(s) == pytest.approx(0.0003, rel=0.1)  # 0.3 mm (identified)
    assert np.std(f_s) == pytest.approx(0.4, rel=0.1)  # 0.4 N (SPEC §1)
    # G2 adds only IMU-angle noise: m' g (1 - cos n) ~ 3.9 N * (2 mrad)^2 / 2 ~ 1e-5 N
    assert np.std(g2) == pytest.approx(0.4, rel=0.1)
    # zero-mean noise: means within 4 standard errors (sigma / sqrt(n)) of the true values;
    # on the ceiling the load cells read F_VA - m' g = 36 - 3.924 = 32.076 N
    assert abs(xs.mean() - x0) < 4 * 0.0003 / math.sqrt(n)
    assert abs(ys.mean() - y0) < 4 * 0.0003 / math.sqrt(n)
    assert abs(f_s.mean() - 32.076) < 4 * 0.4 / math.sqrt(n)
    assert abs(g2.mean() - f_va) < 4 * 0.4 / math.sqrt(n)
