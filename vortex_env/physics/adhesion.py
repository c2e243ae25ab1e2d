"""Adhesion: the critical force (Eq. 1-2), F_ref, the load cells with G2, and the EDF (SPEC §2).

Pure functions and a small state machine for the fan; no gymnasium, no pymunk.
"""

from __future__ import annotations

import math
from collections import deque

from vortex_env.config import EDFConfig, G


def critical_force_imu(mass: float, mu: float, phi: float, theta: float, g: float = G) -> float:
    """Eq. 1 and its clamp Eq. 2 in IMU angles: the least adhesion force that holds the robot [N].

    ``F_c = (m g / mu) sqrt(sin²phi + cos²phi sin²theta) - m g cos(phi) cos(theta)``, clamped at 0
    (``max(0, Eq. 1)``, the physical reading of Eq. 2).

    Args:
        mass: robot mass m [kg].
        mu: wheel-surface friction coefficient [-].
        phi: IMU roll [rad].
        theta: IMU pitch [rad].
        g: gravitational acceleration [m/s^2].
    """
    sp, cp = math.sin(phi), math.cos(phi)
    st, ct = math.sin(theta), math.cos(theta)
    fc = (mass * g / mu) * math.sqrt(sp * sp + cp * cp * st * st) - mass * g * cp * ct
    return fc if fc > 0.0 else 0.0  # = max(0.0, fc), NaN included


def critical_force(mass: float, mu: float, alpha: float, g: float = G) -> float:
    """Eq. 1-2 in the inclination alone: ``max(0, (m g/mu) sin(alpha) - m g cos(alpha))`` [N].

    Args:
        mass: robot mass m [kg].
        mu: wheel-surface friction coefficient [-].
        alpha: surface inclination (0: floor, pi/2: wall) [rad].
        g: gravitational acceleration [m/s^2].
    """
    return max(0.0, (mass * g / mu) * math.sin(alpha) - mass * g * math.cos(alpha))


def reference_force(f_c: float, k_comp: float) -> float:
    """``F_ref = F_c (K + 1)`` [N] from the critical force ``f_c`` [N] and the
    disturbance-compensator gain ``k_comp`` = K in [0, 1] [-]."""
    return f_c * (k_comp + 1.0)


def sliding_margin(mass: float, mu_static: float, mu_kinetic: float, alpha: float,
                   k_comp: float, g: float = G) -> float:
    """What sliding friction holds beyond gravity's in-plane pull at F_ref [N]:
    ``mu_k (F_ref + m g cos(alpha)) - m g sin(alpha)``, with ``F_ref = F_c (K + 1)`` and F_c
    from ``mu_static`` (Eq. 1-2, as the robot computes it).

    Negative: a robot that skids (every skid-steer turn does) slides away down-slope, though it
    holds at rest. With the SPEC's mu 0.6 / 0.5 and K = 0.66 this is so from 26.6 to 40.7 deg,
    where F_c is small or zero but gravity's in-plane part is not.
    """
    f_ref = reference_force(critical_force(mass, mu_static, alpha, g), k_comp)
    return mu_kinetic * (f_ref + mass * g * math.cos(alpha)) - mass * g * math.sin(alpha)


def sliding_friction_sigma(mass: float, mu_static: float, mu_kinetic: float, alpha: float,
                           k_comp: float, mu_variation: float, g: float = G) -> float:
    """One standard deviation [N] of sliding friction at F_ref over a friction field of
    relative spread ``mu_variation`` [-]: ``mu_variation mu_k (F_ref + m g cos(alpha))``."""
    f_ref = reference_force(critical_force(mass, mu_static, alpha, g), k_comp)
    return mu_variation * mu_kinetic * (f_ref + mass * g * math.cos(alpha))


#: the paper's disturbance-compensator gain K (chosen on its ceiling) [-]
PAPER_K_COMP = 0.66
#: the standard deviations of the friction field's sliding friction that the default K keeps in
#: hand on every inclination (``compensator_gain``) [-]
MARGIN_SIGMAS = 3.0


def compensator_gain(mass: float, mu_static: float, mu_kinetic: float, alpha: float,
                     mu_variation: float, g: float = G, k_base: float = PAPER_K_COMP,
                     n_sigma: float = MARGIN_SIGMAS) -> float:
    """The default K [-]: ``k_base``, raised (up to 1) where the sliding margin at F_ref would
    be less than ``n_sigma`` standard deviations of sliding friction over a friction field of
    relative spread ``mu_variation`` [-] (``sliding_margin``).

    The least such K solves ``mu_k (1 - n_sigma mu_variation) (F_c (K + 1) + m g cos(alpha))
    = m g sin(alpha)``, as both sides of the margin's inequality are linear in K. Where F_c is 0
    (static friction alone holds the robot: tan(alpha) <= mu_s, up to 31.0 deg), F_ref is 0
    whatever K is: ``k_base``. On the floor, the ceiling and a vertical wall the paper's K
    already keeps more than that in hand, so K stays 0.66 there; near the friction angle F_c is
    small and the in-plane pull is not (45 deg: K 0.80 instead of 0.66, 1.52 N of margin
    instead of 0.82).
    """
    f_c = critical_force(mass, mu_static, alpha, g)
    hold = mu_kinetic * (1.0 - n_sigma * mu_variation)  # friction per newton of load, kept
    if f_c <= 0.0 or hold <= 0.0:
        return k_base
    k = (mass * g * math.sin(alpha) / hold - mass * g * math.cos(alpha)) / f_c - 1.0
    return min(1.0, max(k_base, k))


def load_cell_reading(f_va: float, edf_mass: float, phi: float, theta: float,
                      noise: float = 0.0, g: float = G) -> float:
    """What the two load cells read [N]: ``F_S = F_VA + m' g cos(phi) cos(theta) + noise``.

    Args:
        f_va: adhesion force F_VA [N].
        edf_mass: mass m' of the EDF on the load cells [kg].
        phi: roll [rad].
        theta: pitch [rad].
        noise: additive measurement noise [N].
        g: gravitational acceleration [m/s^2].
    """
    return f_va + edf_mass * g * math.cos(phi) * math.cos(theta) + noise


def g2_calibration(f_s: float, edf_mass: float, phi: float, theta: float, g: float = G) -> float:
    """G2: the adhesion force from the load cells, ``F_VA = F_S - m' g cos(phi) cos(theta)`` [N].

    Args:
        f_s: load-cell reading F_S [N].
        edf_mass: mass m' of the EDF on the load cells [kg].
        phi: measured IMU roll [rad].
        theta: measured IMU pitch [rad].
        g: gravitational acceleration [m/s^2].
    """
    return f_s - edf_mass * g * math.cos(phi) * math.cos(theta)


def steady_throttle(force: float, cfg: EDFConfig) -> float:
    """The throttle [0-1] whose steady-state force is ``force`` [N] (saturated at 1)."""
    return min(1.0, max(0.0, force / cfg.f_max)) ** (1.0 / cfg.exponent)


class EDF:
    """The ducted fan: throttle T in [0, 1] to adhesion force F_VA [N].

    Steady state ``F = f_max T**exponent``; the force follows it through a transport delay
    ``delay`` [s] and a first-order lag ``tau`` [s], integrated exactly at the physics step ``dt``.
    The throttle is saturated to [0, 1] on input. ``gain`` multiplies the lagged force (the
    world sets it to ``1 + ripple r`` for the thrust ripple; 1: none).
    """

    def __init__(self, cfg: EDFConfig, dt: float) -> None:
        self.cfg = cfg
        self.dt = dt  # physics step [s]
        self._n_delay = int(round(cfg.delay / dt))
        self._alpha = 1.0 - math.exp(-dt / cfg.tau) if cfg.tau > 0 else 1.0
        self._queue: deque[float] = deque(maxlen=self._n_delay + 1)
        self._f_max = cfg.f_max  # [N] (the config is frozen: read once for step())
        self._exponent = cfg.exponent  # [-]
        self.force = 0.0  # current adhesion force F_VA [N]
        self.lagged = 0.0  # the force of the lag alone, before the ripple gain [N]
        self.gain = 1.0  # ripple factor on the lagged force [-]
        self.throttle = 0.0  # last commanded throttle [0-1]
        self.reset(0.0)

    def steady_force(self, throttle: float) -> float:
        """Steady-state force [N] for a throttle in [0, 1]."""
        t = min(1.0, max(0.0, throttle))
        return self.cfg.f_max * t**self.cfg.exponent

    def throttle_for(self, force: float) -> float:
        """The throttle [0-1] whose steady state is ``force`` [N] (saturated at 1)."""
        return steady_throttle(force, self.cfg)

    def reset(self, throttle: float) -> None:
        """Start at the steady state of ``throttle``: spun up while the robot was held."""
        t = min(1.0, max(0.0, throttle))
        self._queue.clear()
        self._queue.extend([t] * (self._n_delay + 1))
        self.throttle = t
        self.force = self.lagged = self.steady_force(t)
        self.gain = 1.0

    def step(self, throttle: float) -> float:
        """Advance one physics step with the commanded ``throttle``; return the new force [N]."""
        # = min(1.0, max(0.0, throttle)) (the same result, NaN included), without the builtins
        t = throttle if throttle > 0.0 else 0.0
        if not t < 1.0:
            t = 1.0
        self.throttle = t
        queue = self._queue
        queue.append(t)  # maxlen drops the oldest: queue[0] is the delayed command
        target = self._f_max * queue[0] ** self._exponent
        force = self.lagged
        force += (target - force) * self._alpha
        self.lagged = force
        force *= self.gain  # x * 1.0 == x: no ripple, the lagged force itself
        self.force = force
        return force

    def power(self, power_max: float, power_exponent: float) -> float:
        """Electrical power [W]: ``power_max (F_steady(T) / f_max)**power_exponent`` at the
        current throttle (momentum theory: power ~ thrust**1.5)."""
        return power_max * self.throttle ** (self._exponent * power_exponent)
