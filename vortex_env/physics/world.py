"""The simulated world: a pymunk space in the panel's plane with the robot, the EDF, the tether and
obstacles, stepped at the physics rate inside each control period (SPEC §1-4).

No gymnasium here. All quantities in SI units, surface coordinates (x along the panel, y up-slope).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import pymunk

from vortex_env.config import PhysicsConfig
from vortex_env.physics.adhesion import EDF
from vortex_env.physics.robot import Robot
from vortex_env.physics.surface import Surface
from vortex_env.physics.tether import NoTether

#: pymunk's collision slop [m]; its default (0.1) would be 10 cm in SI units
COLLISION_SLOP = 1e-4


def obstacle_shapes(body: pymunk.Body, obstacles: Sequence[dict]) -> list[pymunk.Shape]:
    """Static pymunk shapes for obstacle dicts (circle, rect, polygon; surface coordinates [m])."""
    shapes: list[pymunk.Shape] = []
    for ob in obstacles:
        kind = ob.get("type")
        if kind == "circle":
            shapes.append(pymunk.Circle(body, float(ob["radius"]), tuple(ob["center"])))
        elif kind == "rect":
            w, h = ob["size"]
            cx, cy = ob["center"]
            ang = math.radians(float(ob.get("angle_deg", 0.0)))
            c, s = math.cos(ang), math.sin(ang)
            pts = []
            for dx, dy in ((w / 2, h / 2), (-w / 2, h / 2), (-w / 2, -h / 2), (w / 2, -h / 2)):
                pts.append((cx + c * dx - s * dy, cy + s * dx + c * dy))
            shapes.append(pymunk.Poly(body, pts))
        elif kind == "polygon":
            shapes.append(pymunk.Poly(body, [tuple(p) for p in ob["points"]]))
        else:
            raise ValueError(f"obstacle type {kind!r} is not one of ['circle', 'rect', 'polygon']")
    for sh in shapes:
        sh.friction = 0.0
        sh.elasticity = 0.0
    return shapes


class World:
    """Robot + EDF + tether + obstacles on a ``Surface``; ``step`` advances one control period."""

    def __init__(self, cfg: PhysicsConfig, surface: Surface, *, obstacles: Sequence[dict] = (),
                 tether: object | None = None) -> None:
        self.cfg = cfg
        self.surface = surface
        self.space = pymunk.Space()
        self.space.iterations = cfg.sim.solver_iterations
        self.space.collision_slop = COLLISION_SLOP
        self.space.gravity = surface.gravity_vector
        self.robot = Robot(self.space, cfg.robot, cfg.sim)
        self.edf = EDF(cfg.edf, cfg.sim.physics_dt)
        if obstacles:
            self.space.add(*obstacle_shapes(self.space.static_body, obstacles))
        self.tether = tether if tether is not None else NoTether()
        self.time = 0.0  # simulated time since reset [s]
        self.throttle_energy = 0.0  # EDF electrical energy since reset [J]

    # ------------------------------------------------------------------ lifecycle
    def reset(self, position: tuple[float, float], yaw: float, throttle: float) -> None:
        """Robot at rest at ``position`` [m], ``yaw`` [rad]; EDF steady at ``throttle`` [0-1]."""
        self.robot.reset(position, yaw)
        self.edf.reset(throttle)
        self.time = 0.0
        self.throttle_energy = 0.0
        self.tether.reset(self)
        self._update_normal()

    # ------------------------------------------------------------------ forces
    def _update_normal(self) -> float:
        m = self.cfg.robot.mass
        n = self.edf.force + m * self.surface.g_normal - self.tether.normal_pull
        self.robot.normal_force = n
        return n

    def step(self, left: float, right: float, throttle: float) -> None:
        """Advance one control period with wheel commands (fractions of max speed) and throttle."""
        robot, edf, tether = self.robot, self.edf, self.tether
        robot.command(left, right)
        dt = self.cfg.sim.physics_dt
        m = self.cfg.robot.mass
        gx, gy = self.surface.gravity_vector
        g_normal = self.surface.g_normal
        p_max = self.cfg.edf.power_max
        body = robot.body
        # a tether whose pull acts through pymunk joints (the chain) must not be applied again
        apply_pull = getattr(tether, "applies_force", True)
        for _ in range(self.cfg.sim.substeps):
            edf.step(throttle)
            tether.update(self, dt)
            n = edf.force + m * g_normal - tether.normal_pull
            px, py = tether.pull
            robot.pre_step(n, (m * gx + px, m * gy + py))
            if apply_pull and (px or py):
                body.apply_force_at_world_point((px, py), tether.point)
            self.space.step(dt)
            self.throttle_energy += p_max * edf.throttle ** self.cfg.edf.exponent * dt
        self.time += self.cfg.sim.control_dt

    # ------------------------------------------------------------------ readings
    @property
    def normal_force(self) -> float:
        """Total normal force on the wheels [N] (last physics step)."""
        return self.robot.normal_force

    @property
    def detached(self) -> bool:
        """True when the normal force is not positive."""
        return self.robot.normal_force <= 0.0
