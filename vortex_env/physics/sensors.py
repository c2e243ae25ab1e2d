"""The robot's sensors (SPEC §1): motion capture, gyro, IMU, load cells with G2, tether load cell.

All noise is drawn from one ``numpy.random.Generator`` (the env's), so a seed fixes every reading
of an episode: per reading one vector of 7 white-noise draws (11 with vibration: 4 more for
it); the tether's bias at construction and its noise in batches of ``TETHER_BATCH`` pairs.

The motion capture reads the pose ``mocap_latency`` late: the true poses of the last control
periods are kept and the delayed one interpolated linearly between them (a delay of 1.5 control
periods is the mean of the poses 1 and 2 periods ago). The EDF's vibration is an
Ornstein-Uhlenbeck process per signal (IMU roll, pitch, gyro, load cells), scaled by the throttle.
"""

from __future__ import annotations

import math
from collections import deque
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


#: pairs of tether-noise draws taken from the generator at a time [-]
TETHER_BATCH = 256
#: one sensor vector's noise-free draw
_NO_NOISE = (0.0,) * 7
_TWO_PI = 2 * math.pi


class Sensors:
    """Noisy readings of the world's true state; ``enabled=False`` gives exact readings."""

    def __init__(self, cfg: SensorConfig, robot: RobotConfig, rng: np.random.Generator,
                 enabled: bool = True, control_dt: float = 0.02) -> None:
        self.rng = rng
        self.edf_mass = robot.edf_mass  # m' on the load cells [kg]
        s = cfg
        self.sigma = np.array([s.position_sigma, s.position_sigma, s.yaw_sigma, s.gyro_sigma,
                               s.imu_sigma, s.imu_sigma, s.load_cell_sigma])
        self._sigma = self.sigma.tolist()
        # buffer of the standard-normal draws: 7 white, then 4 vibration ones (one call)
        self._draw = np.empty(11 if enabled and cfg.vibrates else 7)
        self.enabled = enabled
        # per-call constants, recomputed when the inclination [rad] or gravity [m/s^2] changes
        self._alpha = self._g = math.nan
        self._neg_sin_alpha = self._cos_alpha = self._edf_weight = 0.0
        # latency: control periods of delay, split into whole periods and the fraction [-]
        delay = cfg.mocap_latency / control_dt
        self._delay_whole = int(math.floor(delay + 1e-9))
        self._delay_frac = max(0.0, delay - self._delay_whole)
        if self._delay_frac < 1e-9:
            self._delay_frac = 0.0
        self._poses: deque[tuple[float, float, float]] = deque(maxlen=self._delay_whole + 2)
        # vibration: Ornstein-Uhlenbeck states (unit variance) of roll, pitch, gyro, load cells
        self._vibrates = enabled and cfg.vibrates
        rho = math.exp(-control_dt / cfg.vibration_tau)
        self._vib_rho, self._vib_kick = rho, math.sqrt(1.0 - rho * rho)
        self._vib_sigma = (cfg.imu_vibration, cfg.imu_vibration, cfg.gyro_vibration,
                           cfg.load_cell_vibration)
        self._vib = [0.0, 0.0, 0.0, 0.0]
        if self._vibrates:  # start in the stationary distribution
            self._vib = rng.standard_normal(4).tolist()
        # the tether's load cell: a bias per body axis for the episode, then white noise
        self._tether_sigma = cfg.tether_sigma if enabled else 0.0
        self.tether_bias = (0.0, 0.0)  # [N], body x, y
        self._tether_draws: list[float] = []  # standard-normal draws not yet used, last first
        if enabled and cfg.tether_bias > 0.0:
            bx, by = rng.uniform(-cfg.tether_bias, cfg.tether_bias, 2).tolist()
            self.tether_bias = (bx, by)

    def delayed_pose(self, x: float, y: float, yaw: float) -> tuple[float, float, float]:
        """Record the true pose of this control period; return the one the motion capture
        reports (``mocap_latency`` late; the oldest pose kept until the buffer has filled)."""
        if not self._delay_whole and not self._delay_frac:
            return x, y, yaw  # no latency: nothing to keep
        poses = self._poses
        poses.append((x, y, yaw))
        n = len(poses)
        i = n - 1 - self._delay_whole  # index of the pose delay_whole periods ago
        if i < 0:
            i = 0
        x0, y0, yaw0 = poses[i]
        f = self._delay_frac
        if not f:
            return x0, y0, yaw0
        x1, y1, yaw1 = poses[i - 1] if i > 0 else poses[0]
        return (x0 + (x1 - x0) * f, y0 + (y1 - y0) * f, yaw0 + (yaw1 - yaw0) * f)

    def tether_reading(self, pull_x: float, pull_y: float, yaw: float, present: bool = True
                       ) -> tuple[float, float]:
        """The tether load cell's reading of the pull ``(pull_x, pull_y)`` [N] (surface frame)
        on a robot at true ``yaw`` [rad]: bias and noise are added in the body frame; the
        result is in the surface frame. No tether (``present=False``): exactly zero."""
        if not present:
            return 0.0, 0.0
        bx, by = self.tether_bias
        sigma = self._tether_sigma
        if sigma:
            draws = self._tether_draws
            if not draws:  # drawn TETHER_BATCH pairs at a time: one generator call
                draws.extend(reversed(self.rng.standard_normal(2 * TETHER_BATCH).tolist()))
            bx, by = bx + sigma * draws.pop(), by + sigma * draws.pop()
        if not (bx or by):
            return pull_x, pull_y
        c, s = math.cos(yaw), math.sin(yaw)
        return pull_x + c * bx - s * by, pull_y + s * bx + c * by

    def read(self, x: float, y: float, yaw: float, yaw_rate: float, alpha: float,
             f_va: float, g: float, throttle: float = 0.0) -> Reading:
        """Readings of the true state on a surface of inclination ``alpha`` under gravity ``g``.

        Call once per control period: the motion capture's delay line advances by one.

        Args:
            x: true position x [m].
            y: true position y [m].
            yaw: true yaw [rad].
            yaw_rate: true yaw rate [rad/s].
            alpha: surface inclination (0: floor, pi/2: wall) [rad].
            f_va: true adhesion force F_VA [N].
            g: gravitational acceleration [m/s^2].
            throttle: the EDF's throttle [0-1]: the vibration's amplitude scales with it.
        """
        x, y, yaw = self.delayed_pose(x, y, yaw)
        # Speed: this runs once per env step. imu_angles, load_cell_reading and g2_calibration
        # are inlined with their constants computed once: the same float operations in the
        # same order (``-sin(alpha) * sin(yaw)``, ``(m' g) cos(phi) cos(theta)``, ...).
        if self.enabled:
            # = (standard_normal(7) * sigma).tolist(), the multiplication in Python floats
            # (drawn into a buffer: the same draws as standard_normal(7), without an allocation)
            # (with vibration 11 draws: map stops at sigma's 7, draw[7:] are the vibration's)
            draw = self.rng.standard_normal(out=self._draw).tolist()
            n0, n1, n2, n3, n4, n5, n6 = map(float.__mul__, draw, self._sigma)
        else:
            n0, n1, n2, n3, n4, n5, n6 = _NO_NOISE
            draw = None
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
        if self._vibrates:
            # Ornstein-Uhlenbeck step of the four vibration states, scaled by the throttle
            kick = self._vib_kick
            rho = self._vib_rho
            vib = self._vib
            vib[0] = rho * vib[0] + kick * draw[7]
            vib[1] = rho * vib[1] + kick * draw[8]
            vib[2] = rho * vib[2] + kick * draw[9]
            vib[3] = rho * vib[3] + kick * draw[10]
            s4, s5, s3, s6 = self._vib_sigma
            n3 += throttle * s3 * vib[2]
            v4, v5, v6 = throttle * s4 * vib[0], throttle * s5 * vib[1], throttle * s6 * vib[3]
        else:
            v4 = v5 = v6 = 0.0
        phi = true_phi + n4 + v4
        theta = true_theta + n5 + v5
        # the load cells see the true angles; G2 corrects with the measured ones
        if v4 or v5:
            true_phi, true_theta = phi - n4 - v4, theta - n5 - v5
        else:
            true_phi, true_theta = phi - n4, theta - n5
        weight = self._edf_weight
        f_s = f_va + weight * math.cos(true_phi) * math.cos(true_theta) + n6  # load_cell_reading
        if v6:
            f_s += v6
        cos_phi, cos_theta = math.cos(phi), math.cos(theta)
        return Reading(x + n0, y + n1, math.remainder(yaw + n2, _TWO_PI), yaw_rate + n3, phi,
                       theta, f_s, f_s - weight * cos_phi * cos_theta,  # g2_calibration
                       cos_phi, cos_theta)
