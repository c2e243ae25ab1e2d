"""Domain randomisation: physical parameters sampled around the nominal config at each reset."""

from __future__ import annotations

import numpy as np

from vortex_env.config import PhysicsConfig, replace
from vortex_env.scenarios import RandomizationConfig


def sample_physics(cfg: PhysicsConfig, r: RandomizationConfig, rng: np.random.Generator
                   ) -> tuple[PhysicsConfig, dict[str, float]]:
    """A copy of ``cfg`` with mu, mass, EDF f_max and tau, servo lag, tether weight and sensor
    noise scaled by ``U(1 - x, 1 + x)`` (x from ``r``); also the sampled values by name."""

    def scale(x: float) -> float:
        return float(rng.uniform(1.0 - x, 1.0 + x))

    k_mu, k_m = scale(r.mu), scale(r.mass)
    robot = replace(cfg.robot, mu_static=cfg.robot.mu_static * k_mu,
                    mu_kinetic=cfg.robot.mu_kinetic * k_mu, mass=cfg.robot.mass * k_m,
                    # its parts scale with it (else a light draw breaks edf_mass < mass)
                    edf_mass=cfg.robot.edf_mass * k_m, wheel_mass=cfg.robot.wheel_mass * k_m,
                    servo_tau=cfg.robot.servo_tau * scale(r.servo_tau))
    edf = replace(cfg.edf, f_max=cfg.edf.f_max * scale(r.f_max), tau=cfg.edf.tau * scale(r.edf_tau))
    tether = replace(cfg.tether, mass_per_length=cfg.tether.mass_per_length * scale(r.tether_mass))
    k_noise = scale(r.noise)
    s = cfg.sensors
    sensors = replace(s, position_sigma=s.position_sigma * k_noise, yaw_sigma=s.yaw_sigma * k_noise,
                      gyro_sigma=s.gyro_sigma * k_noise, imu_sigma=s.imu_sigma * k_noise,
                      load_cell_sigma=s.load_cell_sigma * k_noise)
    out = replace(cfg, robot=robot, edf=edf, tether=tether, sensors=sensors)
    values = {
        "mu_static": robot.mu_static, "mu_kinetic": robot.mu_kinetic, "mass": robot.mass,
        "servo_tau": robot.servo_tau, "edf_f_max": edf.f_max, "edf_tau": edf.tau,
        "tether_mass_per_length": tether.mass_per_length, "noise_scale": k_noise,
    }
    return out, values
