"""A cylindrical surface (a fuselage, a pipe, a tank), unrolled into the plane pymunk simulates.

A cylinder is developable: unrolled, its geometry (distances, headings, the path) is exactly the
plane's, so the robot drives in pymunk's plane as on a flat panel. What varies with position is
physics: the local inclination, hence gravity's in-plane and normal parts, the IMU's tilt and F_c
(Eq. 1-2 on the local tangent plane); and the chassis warp and the skirt's gap of
``curved.py``, which depend on the radius and the heading. No gymnasium, no pymunk.

**Coordinates.** *Horizontal axis* (fuselage, pipe): x along the axis, y along the circumference.
Let ``beta`` be the signed angle from the vertical "up" to the surface normal (pointing into the
robot's space) in the cross-section: the local inclination is ``alpha = |beta|`` (0 floor, 90 deg
wall, 180 deg ceiling). y is chosen up-slope at the scan area's centre ``(x_c, y_c)``, as on a
flat panel, and then

    beta(y) = alpha_c - kappa (y - y_c),    kappa = +1/R outside (convex), -1/R inside (concave)

(going up a fuselage's side leads towards the crown, ``alpha -> 0``; going up inside a pipe leads
towards its top, ``alpha -> 180 deg``). Gravity's in-plane part is ``(0, -g sin beta)`` (along
-y while ``0 < beta < pi``; past the crown it points along +y, as it must) and its normal part
``g cos beta``, as a flat panel's of inclination ``beta``. The area's place is its
circumferential angle ``theta_c`` from the cylinder's top (12 o'clock): outside
``alpha_c = theta_c`` (90 deg: the side, 180 deg: the belly), inside
``alpha_c = 180 deg - theta_c``.
*Vertical axis* (a tank): x along the circumference, y up the axis: a vertical wall everywhere
(``alpha = 90 deg``), constant gravity; only the warp and the skirt gap differ from a flat wall.

**Observation**: the down-slope direction it gives (entries 21-22) is -y scaled by the IMU's
sin(alpha): true on the scan area's side of the crown (or of a pipe's top), which the presets
never cross; beyond it the true down-slope is +y.

**Tether** (stated approximation): the lumped model stays in the unrolled plane with the
gravity split of the scan area's centre (``g_inplane``, ``g_normal`` below): the cable's weight,
drag and ceiling sag are those of a flat panel inclined as the area's centre; the chain model's
links feel the gravity at the robot (the space's gravity, updated with the robot's position).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from vortex_env.config import G, check_choice, check_range
from vortex_env.physics.curved import SIDES, curvature

#: the axis directions of a cylinder
AXES = ("horizontal", "vertical")
#: |sin| or |cos| below this is exactly 0 (as on the flat panel, ``surface.TRIG_ZERO``) [-]
TRIG_ZERO = 1e-12
#: smallest radius the model accepts [m] (assumed: the robot's half-diagonal is 0.167 m; below
#: ~0.25 m its body would touch a concave surface and the second-order warp is no longer exact)
MIN_RADIUS = 0.25

_sin, _cos = math.sin, math.cos


def _snap(x: float) -> float:
    return 0.0 if -TRIG_ZERO < x < TRIG_ZERO else x


def _wrap(angle: float) -> float:
    """``angle`` [rad] wrapped to [-pi, pi]."""
    return math.remainder(angle, 2.0 * math.pi)


@dataclass(frozen=True)
class CylinderSurface:
    """A cylinder of ``radius`` [m] with its ``axis`` horizontal or vertical, the robot on its
    ``side`` (``"outside"``/``"inside"``); the scan area's centre at ``center`` [m] (unrolled
    coordinates) and circumferential angle ``area_angle`` [rad] from the top; gravity ``g``."""

    radius: float  # R [m]
    axis: str = "horizontal"  # "horizontal" (fuselage, pipe) or "vertical" (tank)
    side: str = "outside"  # "outside" (convex) or "inside" (concave)
    area_angle: float = math.pi / 2  # circumferential angle of the area's centre from the top [rad]
    center: tuple[float, float] = (0.0, 0.0)  # the scan area's centre, unrolled [m]
    g: float = G  # gravitational acceleration [m/s^2]

    def __post_init__(self) -> None:
        check_range("radius", self.radius, MIN_RADIUS, 1e9)
        check_choice("cylinder_axis", self.axis, AXES)
        check_choice("cylinder_side", self.side, tuple(SIDES))
        check_range("area_angle", self.area_angle, 0.0, math.pi + 1e-12)
        object.__setattr__(self, "center", (float(self.center[0]), float(self.center[1])))
        # constants of gravity_at, which World calls every physics step
        object.__setattr__(self, "_kappa", curvature(self.radius, self.side))  # [1/m]
        object.__setattr__(self, "_alpha_c", self.alpha_center)  # [rad]
        object.__setattr__(self, "_y_c", self.center[1])  # [m]

    # ------------------------------------------------------------------ geometry
    @property
    def kappa(self) -> float:
        """Signed curvature [1/m]: ``+1/R`` outside, ``-1/R`` inside."""
        return self._kappa

    @property
    def varies(self) -> bool:
        """True if the inclination changes with position (a horizontal axis)."""
        return self.axis == "horizontal"

    @property
    def axis_angle(self) -> float:
        """Direction of the axis in the unrolled plane [rad]: 0 (x) horizontal, pi/2 (y)
        vertical."""
        return 0.0 if self.axis == "horizontal" else math.pi / 2

    @property
    def alpha_center(self) -> float:
        """Local inclination at the scan area's centre [rad]."""
        if not self.varies:
            return math.pi / 2
        return self.area_angle if self.side == "outside" else math.pi - self.area_angle

    def normal_angle(self, x: float, y: float) -> float:
        """Signed ``beta`` [rad] at the unrolled point ``(x, y)`` [m] (module docstring): the
        local inclination is ``|beta|`` (wrapped); past the crown (or the top, inside) it is
        negative, down-slope then being +y."""
        if not self.varies:
            return math.pi / 2
        return self._alpha_c - self._kappa * (y - self._y_c)

    def inclination_at(self, x: float, y: float) -> float:
        """The local inclination ``alpha`` in [0, pi] [rad] at ``(x, y)`` [m]."""
        return abs(_wrap(self.normal_angle(x, y)))

    def gravity_at(self, x: float, y: float) -> tuple[float, float, float]:
        """Gravity at ``(x, y)`` [m]: in-plane ``(g_x, g_y)`` and normal ``g_n`` [m/s^2]
        (``g_n > 0`` presses the robot on)."""
        # = normal_angle and _snap, inlined (this runs every physics step)
        beta = self._alpha_c - self._kappa * (y - self._y_c) if self.axis == "horizontal" \
            else 0.5 * math.pi
        s = _sin(beta)
        c = _cos(beta)
        g = self.g
        return (0.0, -g * (0.0 if -TRIG_ZERO < s < TRIG_ZERO else s),
                g * (0.0 if -TRIG_ZERO < c < TRIG_ZERO else c))

    # ------------------------------------------------------------------ the flat-panel interface
    # (what World and the tethers read of a Surface: here the values at the scan area's centre)
    @property
    def alpha(self) -> float:
        """Inclination at the scan area's centre [rad]."""
        return self.alpha_center

    @property
    def g_inplane(self) -> float:
        """``g sin(alpha)`` at the area's centre [m/s^2] (the lumped tether's cable weight)."""
        return self.g * _snap(_sin(self.alpha_center))

    @property
    def g_normal(self) -> float:
        """``g cos(alpha)`` at the area's centre [m/s^2] (the tether's drag and ceiling sag)."""
        return self.g * _snap(_cos(self.alpha_center))

    @property
    def gravity_vector(self) -> tuple[float, float]:
        """In-plane gravity at the area's centre [m/s^2] (the space's gravity before a reset)."""
        return (0.0, -self.g_inplane)

    def describe(self) -> str:
        """E.g. 'cylinder R 1.88 m, outside, horizontal axis'."""
        return f"cylinder R {self.radius:g} m, {self.side}, {self.axis} axis"
