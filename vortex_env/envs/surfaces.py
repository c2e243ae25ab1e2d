"""The surface of a scenario: the flat panel or a cylinder (``physics/cylinder.py``), and what the
env needs of it besides the world: the IMU that reads the local tilt, and the check that the
unrolled panel fits round the cylinder.

A flat scenario gets the plain ``Surface`` and ``Sensors`` (no wrapper: the tilt of a flat panel
is the same everywhere, so its steps do no extra work).
"""

from __future__ import annotations

import math

from vortex_env.physics.cylinder import CylinderSurface
from vortex_env.physics.sensors import Sensors
from vortex_env.physics.surface import Surface
from vortex_env.scenarios import ScenarioConfig


def area_center(sc: ScenarioConfig) -> tuple[float, float]:
    """The scan area's centre in surface coordinates [m]: its origin (lower-left corner) plus
    the rotated half-diagonal ``R(area_yaw) (S_L/2, S_W/2)``."""
    yaw = math.radians(sc.area_yaw_deg)
    hx, hy = 0.5 * sc.area_length, 0.5 * sc.area_width
    ox, oy = sc.area_origin
    return (ox + math.cos(yaw) * hx - math.sin(yaw) * hy,
            oy + math.sin(yaw) * hx + math.cos(yaw) * hy)


def make_surface(sc: ScenarioConfig, gravity: float) -> Surface | CylinderSurface:
    """The surface of scenario ``sc`` under ``gravity`` [m/s^2]."""
    if sc.surface == "flat":
        return Surface(sc.alpha, gravity)
    return CylinderSurface(radius=sc.radius, axis=sc.cylinder_axis, side=sc.cylinder_side,
                           area_angle=math.radians(sc.area_angle_deg), center=area_center(sc),
                           g=gravity)


def check_unrolled_panel(sc: ScenarioConfig, panel: tuple[float, float, float, float]) -> None:
    """A ``ValueError`` naming ``radius`` if the unrolled panel ``(x0, y0, x1, y1)`` [m] is
    longer round a cylinder than its circumference ``2 pi R`` (it would overlap itself)."""
    if sc.surface != "cylinder":
        return
    x0, y0, x1, y1 = panel
    around = (y1 - y0) if sc.cylinder_axis == "horizontal" else (x1 - x0)  # [m]
    if around > 2.0 * math.pi * sc.radius:
        raise ValueError(f"radius={sc.radius!r} is too small for this area: the unrolled panel is "
                         f"{around:.3g} m round the cylinder (the path and task.panel_margin); "
                         f"allowed >= {around / (2.0 * math.pi):.3g} m")


class LocalTiltSensors(Sensors):
    """The sensors on a cylinder: the IMU (and the load cells' G2) see the local tilt.

    ``read`` takes the flat panel's arguments and replaces the inclination by the signed local
    ``beta`` at the true position (``CylinderSurface.normal_angle``): roll and pitch are those
    of a flat panel tangent there, so Eq. 1-2 give the local F_c.
    """

    surface: CylinderSurface

    @classmethod
    def wrap(cls, sensors: Sensors, surface: Surface | CylinderSurface) -> Sensors:
        """``sensors`` itself on a flat panel; on a cylinder the same sensors (state, generator)
        reading the local tilt."""
        if not isinstance(surface, CylinderSurface):
            return sensors
        new = cls.__new__(cls)
        new.__dict__.update(sensors.__dict__)
        new.surface = surface
        return new

    def read(self, x, y, yaw, yaw_rate, alpha, *args, **kwargs):
        """``Sensors.read`` at the local inclination (``alpha`` [rad] is ignored)."""
        return super().read(x, y, yaw, yaw_rate, self.surface.normal_angle(x, y), *args,
                            **kwargs)
