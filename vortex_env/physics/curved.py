"""Wheel loads of a rigid four-wheel chassis on a cylinder, and the skirt's adhesion loss there.

Pure functions (``math`` only: no pymunk, no gymnasium); :class:`ChassisWarp` is the hook the
robot's per-physics-step load computation calls on a curved surface (``Robot.load_model``).

**The chassis on a cylinder.** Near the robot the cylinder of radius ``R`` is, to second order,
``z = -kappa c^2 / 2`` above the tangent plane at the robot's centre, with ``c`` the coordinate
across the axis and ``kappa`` the signed curvature: ``+1/R`` outside (convex: the surface drops
away from the robot), ``-1/R`` inside (concave). A wheel at body-frame ``(x_i, y_i) = (s_x a,
s_y b)`` (FL FR RL RR: ``s_x, s_y = +-1``) on a robot whose heading makes the angle ``psi`` with the
axis has ``c_i = x_i sin(psi) + y_i cos(psi)``, so

    z_i = -kappa/2 (a^2 sin^2 psi + b^2 cos^2 psi) - kappa a b sin(psi) cos(psi) s_x s_y.

The first part is the same at every wheel (the chassis heaves by it); the second is a *warp*
``s_x s_y`` (the diagonals FL-RR and FR-RL high and low), which a rigid chassis cannot follow:
its four contact points lie in one plane (heave, roll, pitch: three degrees of freedom). Only at
``psi = 0`` (along the axis) and ``psi = 90 deg`` (across) is the warp zero. Each wheel is a
radial spring of stiffness ``k`` (the tyre, ``CurvatureConfig.wheel_stiffness``, assumed), so
with all four wheels down the loads are

    N_i = N/4 + s_x F_x h / (4 a) + s_y F_y h / (4 b) + s_x s_y w,   w = -k kappa a b sin(2 psi) / 2

the flat panel's loads (the robot's, ``robot.py``: ``N/4`` each plus the load transfer of the
in-plane force ``(F_x, F_y)``, body frame, acting at the CM height ``h``) plus the warp load
``w``. The ``s_x s_y`` pattern carries no net force and no moment, so statics is unchanged.
If a wheel's load would be negative it lifts (the paper's Section III: "only three wheels can be
in direct contact"): the remaining three carry the loads statics alone fixes (three equations:
``sum N_i = N`` and the two moments, three unknowns), which is the four-wheel solution shifted
along the ``s_x s_y`` pattern until the lifted wheel carries zero:

    N_i <- N_i - N_L s_x,i s_y,i s_x,L s_y,L       (L: the wheel with the least load)

(the lifted wheel's gap is then ``4 |N_L| / k``). The fourth wheel lifts where
``|w| = N/4`` without load transfer: at ``R = 2 k a b |sin 2 psi| / N``. A wheel still negative
after the shift is set to zero (two-wheel support: the robot would tip; tipping is not
modelled, as on the flat panel). As ``R -> inf``, ``w -> 0`` and the loads are the flat panel's.

Neglected: the tilt of the wheels' normals against each other (``+-b/R``, 0.05 rad on a 1.88 m
fuselage: the normal force is ``N cos(b/R)``, 0.1 % less), the variation of gravity between the
wheels (the in-plane gravity is evaluated at the centre), and the wheels' own curvature.

**The skirt's adhesion loss.** The skirt seals against a flat panel with a nominal gap ``g_0``;
on a cylinder its rim, of half-width ``w_s`` across the axis, stands off the surface by up to
the sagitta ``s = w_s^2 / (2 R)`` more (inside or outside). The assumed model: the adhesion
force scales with the nominal over the effective gap, ``F = F_flat g_0 / (g_0 + s)``
(:func:`adhesion_factor`; ``CurvatureConfig.skirt_gap``, ``skirt_half_width``, both assumed, to be
identified on the robot), whatever the heading: the EDF's force at a given throttle is that of
the flat panel times this factor, and the load cells measure the reduced force.
"""

from __future__ import annotations

import math

#: sign pattern s_x s_y of the warp mode per wheel: FL (+1, +1), FR (+1, -1), RL (-1, +1),
#: RR (-1, -1) (the order of ``robot.WHEEL_SIGNS``)
WARP_SIGNS = (1.0, -1.0, -1.0, 1.0)
#: the sides of a cylinder the robot can be on, and the sign of their curvature
SIDES = {"outside": 1.0, "inside": -1.0}

_sin = math.sin


def curvature(radius: float, side: str) -> float:
    """Signed curvature ``kappa`` [1/m] of a cylinder of ``radius`` [m] seen from ``side``:
    ``+1/R`` outside (convex), ``-1/R`` inside (concave); ``radius = inf``: 0 (flat)."""
    if side not in SIDES:
        raise ValueError(f"side={side!r} is not allowed; choose one of {list(SIDES)}")
    if not radius > 0.0:
        raise ValueError(f"radius={radius!r} is out of range; allowed (0, inf]")
    return SIDES[side] / radius


def warp_load(kappa: float, a: float, b: float, heading: float, stiffness: float) -> float:
    """The warp load ``w = -k kappa a b sin(2 psi) / 2`` [N] (module docstring): with the four
    wheels down, FL and RR carry ``+w`` more, FR and RL ``w`` less than on a flat panel.

    Args:
        kappa: signed curvature [1/m] (:func:`curvature`).
        a: wheel x offset (wheels at x = +-a) [m].
        b: half track (wheels at y = +-b) [m].
        heading: angle from the cylinder's axis to the robot's heading [rad].
        stiffness: radial stiffness k of one wheel [N/m].
    """
    return -0.5 * stiffness * kappa * a * b * _sin(2.0 * heading)


def flat_loads(normal_force: float, force_body: tuple[float, float], a: float, b: float,
               com_height: float) -> tuple[float, float, float, float]:
    """The flat panel's wheel loads (FL, FR, RL, RR) [N], as ``Robot.pre_step`` computes them:
    ``N/4 +- F_x h / (4a) +- F_y h / (4b)``.

    Args:
        normal_force: total normal force N [N].
        force_body: in-plane external force at the CM height, body frame (x forward) [N].
        a, b: wheel offsets [m].
        com_height: CM height h [m].
    """
    fx, fy = force_body
    dx = fx * com_height / (4.0 * a)
    dy = fy * com_height / (4.0 * b)
    base = normal_force / 4.0
    return (base + dx + dy, base + dx - dy, base - dx + dy, base - dx - dy)


def contact_loads(n_fl: float, n_fr: float, n_rl: float, n_rr: float, warp: float
                  ) -> tuple[float, float, float, float]:
    """Loads (FL, FR, RL, RR) [N] of a rigid chassis: the flat loads ``n_*`` [N] plus the warp
    load ``warp`` [N] (:func:`warp_load`), with a wheel lifted (zero) where it would pull.

    Four wheels down if every load is positive; else the least loaded wheel lifts and the
    others carry the three-wheel loads of statics (module docstring); a load still negative then
    is set to 0 (two-wheel support, tipping not modelled).
    """
    fl = n_fl + warp
    fr = n_fr - warp
    rl = n_rl - warp
    rr = n_rr + warp
    low = fl
    if fr < low:
        low = fr
    if rl < low:
        low = rl
    if rr < low:
        low = rr
    if low > 0.0:  # four wheels down
        return fl, fr, rl, rr
    # the wheel with the least load lifts: shift along s_x s_y until it carries zero (the first
    # of equal ones, FL FR RL RR)
    # (low <= 0: the lifted wheel's diagonal gains |low|, the other diagonal loses it)
    if fl == low or rr == low:  # the lifted wheel on the s_x s_y = +1 diagonal (FL-RR)
        fl, rr, fr, rl = fl - low, rr - low, fr + low, rl + low
    else:  # on the s_x s_y = -1 diagonal (FR-RL)
        fl, rr, fr, rl = fl + low, rr + low, fr - low, rl - low
    return (fl if fl > 0.0 else 0.0, fr if fr > 0.0 else 0.0, rl if rl > 0.0 else 0.0,
            rr if rr > 0.0 else 0.0)


def wheel_loads(radius: float, side: str, a: float, b: float, heading: float,
                normal_force: float, force_body: tuple[float, float], com_height: float,
                stiffness: float) -> tuple[float, float, float, float]:
    """The four wheel loads (FL, FR, RL, RR) [N] of the rigid chassis on a cylinder.

    Args:
        radius: cylinder radius R [m] (``math.inf``: a flat panel).
        side: ``"outside"`` (convex) or ``"inside"`` (concave).
        a: wheel x offset (wheels at x = +-a) [m].
        b: half track (wheels at y = +-b) [m].
        heading: angle from the cylinder's axis to the robot's heading [rad].
        normal_force: total normal force N pressing the robot on [N].
        force_body: in-plane external force at the CM height, body frame [N] (load transfer).
        com_height: CM height h [m].
        stiffness: radial stiffness k of one wheel [N/m].
    """
    if not normal_force > 0.0:  # off the surface
        return (0.0, 0.0, 0.0, 0.0)
    n = flat_loads(normal_force, force_body, a, b, com_height)
    return contact_loads(*n, warp_load(curvature(radius, side), a, b, heading, stiffness))


def lift_radius(a: float, b: float, heading: float, normal_force: float,
                stiffness: float) -> float:
    """The radius [m] below which a wheel lifts without load transfer: ``2 k a b |sin 2psi| / N``
    (where ``|w| = N/4``); ``a, b`` [m], ``heading`` from the axis [rad], ``normal_force`` [N],
    ``stiffness`` [N/m]."""
    return 2.0 * stiffness * a * b * abs(_sin(2.0 * heading)) / normal_force


def sagitta(half_width: float, radius: float) -> float:
    """The skirt rim's stand-off ``s = w_s^2 / (2 R)`` [m] for a half-width ``w_s`` [m] on a
    cylinder of radius ``R`` [m] (0 for ``R = inf``)."""
    return half_width * half_width / (2.0 * radius)


def adhesion_factor(radius: float, half_width: float, gap: float) -> float:
    """The adhesion force on a cylinder over that on a flat panel, ``g_0 / (g_0 + s)`` [-]
    (the assumed gap model of the module docstring); ``radius`` R, ``half_width`` w_s,
    ``gap`` g_0 in [m]."""
    return gap / (gap + sagitta(half_width, radius))


class ChassisWarp:
    """``Robot.load_model`` on a cylinder: ``(yaw, n_fl, n_fr, n_rl, n_rr) -> loads`` [N].

    ``yaw`` [rad] is the chassis angle in the unrolled surface plane, ``axis_angle`` [rad] the
    direction of the cylinder's axis there (0: along x; pi/2: along y); the flat loads come from
    ``Robot.pre_step``. Picklable (plain floats).
    """

    def __init__(self, kappa: float, axis_angle: float, a: float, b: float,
                 stiffness: float) -> None:
        self.kappa = kappa  # signed curvature [1/m]
        self.axis_angle = axis_angle  # [rad]
        # -k kappa a b / 2: the warp load at sin(2 psi) = 1 [N]
        self._w_max = -0.5 * stiffness * kappa * a * b

    def __call__(self, yaw: float, n_fl: float, n_fr: float, n_rl: float, n_rr: float
                 ) -> tuple[float, float, float, float]:
        return contact_loads(n_fl, n_fr, n_rl, n_rr,
                             self._w_max * _sin(2.0 * (yaw - self.axis_angle)))
