"""An alpha-beta observer of the robot's offset from its segment's line, from the env's noisy
readings: the memory key ``cross_track_observer_s`` (``train.memory``) shows the policy its
estimate instead of the newest reading.

Per decision of length ``dt`` [s], from the last observation ``last`` to the new one ``obs``
(the env's 28 entries, ``vortex_env.envs.observation``):

- predict: ``c <- c + dt (d - v sin(seg - yaw))``, ``v`` the last speed (entry 11), the sine
  the last segment direction's (entry 27), ``d`` the robot's sideways drift beyond its heading
  (a crab angle's, from creep and the wheels' slip) [m/s];
- correct by the innovation ``e = ct - c`` (``ct`` entry 10): ``c <- c + a e``,
  ``d <- d + b e / dt``, with ``a = 1 - exp(-dt / tau)`` and ``b = a^2 / (2 - a)``;
- restart at the reading, ``c <- ct``, ``d <- 0``, where ``|e|`` exceeds ``OBSERVER_GATE_M``
  (a new segment's line).

On the PID's ceiling episode (seed 1000) the estimate at tau 0.5 s is 0.058 mm RMS from the
true offset, the reading 0.30 mm (the motion capture's noise); without the drift state it
lags 0.05-0.17 mm behind (the robot crabs ~3 mrad off its heading).
"""

from __future__ import annotations

import math

import numpy as np

from vortex_env.envs import observation as O

#: a reading farther than this from the prediction restarts the observer there [m] (a new
#: segment's line moves the offset by centimetres; the position noise is 0.3 mm per axis)
OBSERVER_GATE_M = 0.002


def observe(estimate: np.ndarray, drift: np.ndarray, last: np.ndarray, obs: np.ndarray,
            dt: float, tau: float) -> tuple[np.ndarray, np.ndarray]:
    """The estimates ``(offset [m], drift [m/s])`` of ``n`` robots after one decision of ``dt``
    [s], from the last and the new observations ``(n, 28)``; ``tau`` the time constant [s]."""
    a = 1.0 - math.exp(-dt / tau)
    b = a * a / (2.0 - a)
    sin = last[:, O.SEGMENT_DIR.stop - 1].astype(np.float64)  # sin(seg - yaw)
    rate = drift - last[:, O.SPEED].astype(np.float64) * sin  # d(offset)/dt [m/s]
    predicted = estimate + dt * rate
    reading = obs[:, O.CROSS_TRACK].astype(np.float64)
    e = reading - predicted
    jump = np.abs(e) > OBSERVER_GATE_M
    return np.where(jump, reading, predicted + a * e), np.where(jump, 0.0, drift + b * e / dt)
