"""The robot's sensors (SPEC §1): motion capture, gyro, IMU and load cells with G2.

All noise is drawn from one ``numpy.random.Generator`` (the env's), one vector per reading, so a
seed fixes every reading of an episode.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vortex_env.config import RobotConfig, SensorConfig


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
    cos_phi: float  # cos(phi) of the measured roll [-]
    cos_theta: float  # cos(theta) of the measured pitch [-]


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
        self._draw = np.empty(7)  # buffer of the standard-normal draws
        self.enabled = enabled
        # per-call constants, recomputed when the inclination [rad] or gravity [m/s^2] changes
        self._alpha = self._g = math.nan
        self._neg_sin_alpha = self._cos_alpha = self._edf_weight = 0.0

    def read(self, x: float, y: float, yaw: float, yaw_rate: float, alpha: float,
             f_va: float, g: float) -> Reading:
        """Readings of the true state on a surface of inclination ``alpha`` under gravity ``g``.

        Args:
            x: true position x [m].
            y: true position y [m].
            yaw: true yaw [rad].
            yaw_rate: true yaw rate [rad/s].
            alpha: surface inclination (0: floor, pi/2: wall) [rad].
            f_va: true adhesion force F_VA [N].
            g: gravitational acceleration [m/s^2].
        """
        # Speed: this runs once per env step. imu_angles, load_cell_reading and g2_calibration
        # are inlined with their constants computed once: the same float operations in the
        # same order (``-sin(alpha) * sin(yaw)``, ``(m' g) cos(phi) cos(theta)``, ...).
        if self.enabled:
            # = (standard_normal(7) * sigma).tolist(), the multiplication in Python floats
            # (drawn into a buffer: the same draws as standard_normal(7), without an allocation)
            draw = self.rng.standard_normal(out=self._draw).tolist()
            n0, n1, n2, n3, n4, n5, n6 = map(float.__mul__, draw, self._sigma)
        else:
            n0, n1, n2, n3, n4, n5, n6 = _NO_NOISE
        if alpha != self._alpha or g != self._g:
            self._alpha, self._g = alpha, g
            self._neg_sin_alpha = -math.sin(alpha)
            self._cos_alpha = math.cos(alpha)
            self._edf_weight = self.edf_mass * g  # m' g [N]
        # true IMU angles: = imu_angles(alpha, yaw)
        neg_sa = self._neg_sin_alpha
        t = -(neg_sa * math.sin(yaw))  # -down_x, clamped to [-1, 1] as max(-1, min(1, t))
        if not t < 1.0:
            t = 1.0
        true_theta = math.asin(t if t > -1.0 else -1.0)
        true_phi = math.atan2(neg_sa * math.cos(yaw), self._cos_alpha)
        phi = true_phi + n4
        theta = true_theta + n5
        # the load cells see the true angles; G2 corrects with the measured ones
        true_phi, true_theta = phi - n4, theta - n5
        weight = self._edf_weight
        f_s = f_va + weight * math.cos(true_phi) * math.cos(true_theta) + n6  # load_cell_reading
        cos_phi, cos_theta = math.cos(phi), math.cos(theta)
        return Reading(x + n0, y + n1, math.remainder(yaw + n2, _TWO_PI), yaw_rate + n3, phi,
                       theta, f_s, f_s - weight * cos_phi * cos_theta,  # g2_calibration
                       cos_phi, cos_theta)
