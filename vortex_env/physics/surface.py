"""The inclined flat panel: gravity split into in-plane and normal parts, and IMU angles (SPEC §1).

Surface coordinates: x along the panel's horizontal, y up-slope (for 0 < alpha < 180 deg), z the
surface normal pointing away from the panel into the space the robot lives in. The inclination
``alpha`` is the angle between the surface normal and the vertical: 0 floor, pi/2 wall, pi ceiling.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from vortex_env.config import G, check_range

#: |sin| or |cos| below this is exactly 0: cos(pi/2) is 6e-17 in floats, which left a wall robot
#: with the fan off a normal force of 1e-15 N, never "detached" [-]
TRIG_ZERO = 1e-12
#: slack above pi of the inclination check: radians(180) may round above math.pi [rad]
ALPHA_ROUNDING = 1e-12


def _snap(x: float) -> float:
    return 0.0 if abs(x) < TRIG_ZERO else x


@dataclass(frozen=True)
class Surface:
    """A flat panel of inclination ``alpha`` [rad] under gravity ``g`` [m/s^2]."""

    alpha: float  # inclination [rad], 0 floor .. pi ceiling
    g: float = G  # gravitational acceleration [m/s^2]

    def __post_init__(self) -> None:
        # [0, pi] with room for the rounding of radians(180)
        check_range("alpha", self.alpha, 0.0, math.pi + ALPHA_ROUNDING)

    @classmethod
    def from_degrees(cls, inclination_deg: float, g: float = G) -> Surface:
        """Surface from an inclination in degrees, validated to [0, 180]."""
        check_range("inclination_deg", inclination_deg, 0.0, 180.0)
        return cls(math.radians(inclination_deg), g)

    @property
    def g_inplane(self) -> float:
        """Magnitude of gravity's in-plane part, ``g sin(alpha)`` [m/s^2], pointing down-slope."""
        return self.g * _snap(math.sin(self.alpha))

    @property
    def g_normal(self) -> float:
        """Gravity's normal part ``g cos(alpha)`` [m/s^2]; positive presses the robot on."""
        return self.g * _snap(math.cos(self.alpha))

    @property
    def gravity_vector(self) -> tuple[float, float]:
        """In-plane gravity in surface coordinates [m/s^2]: (0, -g sin(alpha))."""
        return (0.0, -self.g_inplane)

    def inclination_at(self, x: float, y: float) -> float:
        """The inclination at ``(x, y)`` [m]: ``alpha`` [rad] everywhere on a flat panel (a
        cylinder's varies: ``cylinder.CylinderSurface``)."""
        return self.alpha


def imu_angles(alpha: float, psi: float) -> tuple[float, float]:
    """Roll and pitch ``(phi, theta)`` [rad] of a robot with yaw ``psi`` on a panel ``alpha`` [rad].

    The body frame is the surface frame rotated by ``psi`` about the normal. With ZYX
    (yaw-pitch-roll) angles of the body relative to gravity, the world "down" direction expressed in
    the body frame is ``(-sin(theta), sin(phi) cos(theta), cos(phi) cos(theta))`` (body z pointing
    into the surface). The in-plane down-slope unit vector in body coordinates is
    ``(-sin(psi), -cos(psi))`` (y up-slope), so down = ``sin(alpha)(-sin psi, -cos psi) +
    cos(alpha) z``. Hence ``cos(phi)cos(theta) = cos(alpha)`` and
    ``sin²phi + cos²phi sin²theta = sin²alpha``, as SPEC §1 requires.
    """
    sa, ca = math.sin(alpha), math.cos(alpha)
    down_x = -sa * math.sin(psi)
    down_y = -sa * math.cos(psi)
    theta = math.asin(max(-1.0, min(1.0, -down_x)))
    phi = math.atan2(down_y, ca)
    return phi, theta


def inclination_from_imu(phi: float, theta: float) -> float:
    """Inclination ``alpha`` [rad] recovered from roll and pitch: ``acos(cos phi cos theta)``."""
    return math.acos(max(-1.0, min(1.0, math.cos(phi) * math.cos(theta))))
