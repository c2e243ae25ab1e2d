"""The robot's body, wheels and servos, and its wheel-surface contact (flat and curved).

Part of :mod:`vortex_env.config`; SI units, validated in ``__post_init__``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from vortex_env.validation import check_range


@dataclass(frozen=True)
class RobotConfig:
    """The skid-steer robot body, wheels and servos (SPEC §1)."""

    mass: float = 2.21  # total mass m with sensors [kg] (paper)
    edf_mass: float = 0.40  # EDF assembly mass on the load cells m' [kg] (assumed)
    length: float = 0.25  # body length L [m] (assumed)
    width: float = 0.22  # body width W [m] (assumed)
    wheel_a: float = 0.09  # wheel x offset a: wheels at x = +-a [m] (assumed)
    wheel_b: float = 0.10  # half track b: wheels at y = +-b [m] (assumed)
    wheel_radius: float = 0.030  # wheel radius r [m] (assumed)
    wheel_mass: float = 0.10  # mass of each wheel + servo, part of ``mass`` [kg] (assumed)
    com_height: float = 0.04  # centre-of-mass height h above the surface [m] (assumed)
    mu_static: float = 0.6  # wheel-surface static friction coefficient [-] (assumed)
    mu_kinetic: float = 0.5  # wheel-surface sliding friction coefficient [-] (assumed)
    max_wheel_speed: float = 0.18  # wheel ground speed at the servo's 57 rpm [m/s] (assumed)
    servo_tau: float = 0.03  # servo speed response time constant [s] (assumed)
    stick_speed: float = 1e-3  # slip speed below which a wheel counts as sticking [m/s] (assumed)
    # the d'Alembert force -m a of the chassis' acceleration at the CM height moves load between
    # the wheels like any in-plane force (peaks of ~2 m/s^2 move ~14 % of a wheel's load)
    inertial_load_transfer: bool = True
    pitch_tau: float = 0.02  # lag of that load shift: the chassis rocking on its tyres [s]

    def __post_init__(self) -> None:
        check_range("robot.mass", self.mass, 0, lo_open=True)
        check_range("robot.edf_mass", self.edf_mass, 0, self.mass, hi_open=True)
        check_range("robot.length", self.length, 0, lo_open=True)
        check_range("robot.width", self.width, 0, lo_open=True)
        check_range("robot.wheel_a", self.wheel_a, 0, self.length / 2, lo_open=True)
        check_range("robot.wheel_b", self.wheel_b, 0, self.width / 2, lo_open=True)
        check_range("robot.wheel_radius", self.wheel_radius, 0, lo_open=True)
        check_range("robot.wheel_mass", self.wheel_mass, 0, self.mass / 8, lo_open=True)
        if self.inertia <= 4 * self.wheel_mass * (self.wheel_a**2 + self.wheel_b**2):
            raise ValueError(
                f"robot.wheel_mass={self.wheel_mass!r} is too large: the wheels' yaw inertia "
                f"exceeds the body's; allowed below "
                f"{self.inertia / (4 * (self.wheel_a**2 + self.wheel_b**2)):.4g} kg"
            )
        check_range("robot.com_height", self.com_height, 0)
        check_range("robot.mu_static", self.mu_static, 0, 5, lo_open=True)
        check_range("robot.mu_kinetic", self.mu_kinetic, 0, self.mu_static, lo_open=True)
        check_range("robot.max_wheel_speed", self.max_wheel_speed, 0, 10, lo_open=True)
        check_range("robot.servo_tau", self.servo_tau, 0, 10)
        check_range("robot.stick_speed", self.stick_speed, 0, 1, lo_open=True)
        check_range("robot.pitch_tau", self.pitch_tau, 1e-4, 1.0)
        if not isinstance(self.inertial_load_transfer, bool):
            raise ValueError(f"robot.inertial_load_transfer={self.inertial_load_transfer!r} "
                             "must be true or false")

    @property
    def half_diagonal(self) -> float:
        """Half the body's diagonal [m]: the radius obstacles are inflated by."""
        return 0.5 * math.hypot(self.length, self.width)

    @property
    def inertia(self) -> float:
        """Yaw moment of inertia of the body as a uniform box [kg m^2]."""
        return self.mass * (self.length**2 + self.width**2) / 12.0


@dataclass(frozen=True)
class ServoConfig:
    """The wheel servos' imperfections beyond their first-order lag (``robot.servo_tau``).

    Per wheel: the side's command is quantised to the servo's speed resolution and zeroed
    inside a dead band, multiplied by the wheel's own gain (radius tolerance and calibration:
    ``U(1 - gain_mismatch, 1 + gain_mismatch)`` per wheel and episode), and limited by the
    torque-speed line of the motor, ``|v| <= no_load_speed (1 - torque / stall_torque)``, with
    the torque the wheel's friction force times its radius in the last physics step.
    """

    # XL430-class servo: 0.229 rev/min per unit at r = 0.03 m: 0.229 * 2 pi / 60 * 0.03
    speed_quantum: float = 0.00072  # speed resolution of the command [m/s] (XL430 class:
    # 0.229 rev/min per unit at r = 0.03 m); 0: continuous
    dead_band: float = 0.00072  # |command| below this gives no motion [m/s] (assumed: one unit)
    gain_mismatch: float = 0.02  # per-wheel gain half-width [-] (assumed: +-0.6 mm on the
    # 30 mm wheel radius and the servos' calibration)
    stall_torque: float = 1.4  # motor stall torque [N m] (XL430-W250 class at 11.1 V); inf: no
    # torque-speed limit
    no_load_speed: float = 0.192  # wheel ground speed with no load [m/s] (61 rev/min at r)

    def __post_init__(self) -> None:
        check_range("servo.speed_quantum", self.speed_quantum, 0, 0.1)
        check_range("servo.dead_band", self.dead_band, 0, 0.1)
        check_range("servo.gain_mismatch", self.gain_mismatch, 0, 0.5)
        if self.stall_torque != math.inf:
            check_range("servo.stall_torque", self.stall_torque, 0, 1e3, lo_open=True)
        check_range("servo.no_load_speed", self.no_load_speed, 0, 10, lo_open=True)

    @classmethod
    def off(cls) -> ServoConfig:
        """Ideal servos: continuous commands, equal gains, no torque limit."""
        return cls(speed_quantum=0.0, dead_band=0.0, gain_mismatch=0.0, stall_torque=math.inf)


@dataclass(frozen=True)
class ContactConfig:
    """Wheel-surface contact beyond Coulomb's law: lateral creep and friction over the panel.

    *Creep*: a rolling wheel under a side load F_y drifts sideways at the slip angle
    ``F_y / (cornering_stiffness N)`` (the linear range of a tyre's side force), so a robot
    driving across a wall at speed v crabs down-slope at ``v m g / (cornering_stiffness N)``;
    a wheel at rest does not creep. *Friction field*: mu_s and mu_k are multiplied by
    ``1 + mu_variation f(x, y)``, f a seeded, smooth, unit-variance random field (a sum of
    ``MU_FIELD_MODES`` plane waves of wavelength ``mu_length``), drawn per episode.
    """

    cornering_stiffness: float = 20.0  # side force per load per rad of slip [1/rad] (assumed:
    # small solid rubber wheels, stiffer for their load than car tyres at 10-20); inf: no creep
    mu_variation: float = 0.03  # relative std of mu over the panel [-] (assumed)
    mu_length: float = 0.2  # wavelength of the friction field [m] (assumed)

    def __post_init__(self) -> None:
        if self.cornering_stiffness != math.inf:
            check_range("contact.cornering_stiffness", self.cornering_stiffness, 0, 1e4,
                        lo_open=True)
        check_range("contact.mu_variation", self.mu_variation, 0, 0.3)
        check_range("contact.mu_length", self.mu_length, 0.01, 100)

    @classmethod
    def off(cls) -> ContactConfig:
        """Pure Coulomb contact with one mu everywhere."""
        return cls(cornering_stiffness=math.inf, mu_variation=0.0)


@dataclass(frozen=True)
class CurvatureConfig:
    """The curved-surface model (``vortex_env/physics/curved.py``): chassis warp and skirt gap.

    Used only on a cylinder (``surface="cylinder"``); a flat panel never reads them.
    """

    # radial stiffness of one wheel's tyre: decides when a rigid chassis rests on three wheels
    # on a cylinder (the fourth lifts below R = 2 k a b |sin 2psi| / N: 9 m at 45 deg, 40 N)
    wheel_stiffness: float = 2.0e4  # [N/m] (assumed: a 60 mm rubber-tyred wheel, 20 N/mm)
    skirt_gap: float = 0.010  # nominal skirt-to-surface gap on a flat panel g_0 [m] (assumed)
    skirt_half_width: float = 0.10  # skirt half-width w_s across the axis [m] (assumed: = b)

    def __post_init__(self) -> None:
        check_range("curvature.wheel_stiffness", self.wheel_stiffness, 0, 1e8, lo_open=True)
        check_range("curvature.skirt_gap", self.skirt_gap, 0, 0.1, lo_open=True)
        check_range("curvature.skirt_half_width", self.skirt_half_width, 0, 1, lo_open=True)
