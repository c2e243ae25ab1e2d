"""The robot's sensors (SPEC §1): motion capture, gyro, IMU and load cells with G2.

All noise is drawn from one ``numpy.random.Generator`` (the env's), one vector per reading, so a
seed fixes every reading of an episode.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vortex_env.config import RobotConfig, SensorConfig
from vortex_env.physics.adhesion import g2_calibration, load_cell_reading
from vortex_env.physics.surface import imu_angles


@dataclass(slots=True)
class Reading:
    """One set of sensor readings."""

    x: float  # motion-capture position x [m]
    y: float  # motion-capture position y [m]
    yaw: float  # motion-capture yaw [rad]
    yaw_rate: float  # gyro yaw rate [rad/s]
    phi: float  # IMU roll [rad]
    theta: float  # IMU pitch [rad]
    load_cells: float  # load-cell force F_S [N]
    f_va: float  # adhesion force after G2 calibration [N]


#: one sensor vector's noise-free draw
_NO_NOISE = (0.0,) * 7
_TWO_PI = 2 * math.pi


class Sensors:
    """Noisy readings of the world's true state; ``enabled=False`` gives exact readings."""

    def __init__(self, cfg: SensorConfig, robot: RobotConfig, rng: np.random.Generator,
                 enabled: bool = True) -> None:
        self.rng = rng
        self.edf_mass = robot.edf_mass  # m' on the load cells [kg]
        s = cfg
        self.sigma = np.array([s.position_sigma, s.position_sigma, s.yaw_sigma, s.gyro_sigma,
                               s.imu_sigma, s.imu_sigma, s.load_cell_sigma])
        self._sigma = self.sigma.tolist()
        self.enabled = enabled

    def read(self, x: float, y: float, yaw: float, yaw_rate: float, alpha: float,
             f_va: float, g: float) -> Reading:
        """Readings of the true pose [m, rad], yaw rate [rad/s] and adhesion force [N]."""
        if self.enabled:
            # = (standard_normal(7) * sigma).tolist(), the multiplication in Python floats
            n0, n1, n2, n3, n4, n5, n6 = map(float.__mul__, self.rng.standard_normal(7).tolist(),
                                             self._sigma)
        else:
            n0, n1, n2, n3, n4, n5, n6 = _NO_NOISE
        true_phi, true_theta = imu_angles(alpha, yaw)
        phi = true_phi + n4
        theta = true_theta + n5
        # the load cells see the true angles; G2 corrects with the measured ones
        true_phi, true_theta = phi - n4, theta - n5
        f_s = load_cell_reading(f_va, self.edf_mass, true_phi, true_theta, n6, g)
        return Reading(x + n0, y + n1, math.remainder(yaw + n2, _TWO_PI), yaw_rate + n3, phi,
                       theta, f_s, g2_calibration(f_s, self.edf_mass, phi, theta, g))
