"""The simulated world: a pymunk space in the panel's plane with the robot, the EDF, the tether and
obstacles, stepped at the physics rate inside each control period (SPEC §1-4).

No gymnasium here. All quantities in SI units, surface coordinates (x along the panel, y up-slope).

Speed: the physics-step loop calls Chipmunk's ``cpSpaceStep`` through pymunk's cffi ``lib``
(:mod:`vortex_env.physics.chipmunk`) instead of ``Space.step``, whose bookkeeping (deferred
adds and removes, keeping removed shapes alive for one step, post-step callbacks, the new-body
mass check, the lock for Python collision callbacks) is only needed while such work is pending:
``Space.step`` is used for the first step after a change, whenever any is queued, and always
once a collision handler is registered.

On a ``CylinderSurface`` (``cylinder.py``) three things differ from a flat panel: where the
inclination varies (a horizontal axis) the in-plane and normal gravity are those at the robot's
centre, re-evaluated every physics step (the space's gravity too, so the wheels and chain links
feel it); the EDF's force is the flat panel's times ``curved.adhesion_factor`` (the skirt's
larger gap); and the wheel loads include the rigid chassis' warp (``curved.ChassisWarp`` as
``Robot.load_model``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pymunk
from pymunk.autogeometry import convex_decomposition

from vortex_env.config import PhysicsConfig
from vortex_env.physics.adhesion import EDF
from vortex_env.physics.chipmunk import cp, space_handle, space_needs_wrapper
from vortex_env.physics.friction_field import FrictionField
from vortex_env.physics.robot import Robot
from vortex_env.physics.surface import Surface
from vortex_env.physics.tether_base import NoTether, TetherBase

_set_gravity = cp.cpSpaceSetGravity
_space_step = cp.cpSpaceStep

#: yaw change after which the friction field is looked up again however little the robot moved:
#: at the wheels' 0.13 m from the centre, 0.02 rad moves them 2.7 mm, under a grid cell [rad]
FRICTION_YAW_STEP = 0.02
#: standard-normal draws of the thrust ripple taken from the generator at a time [-]
RIPPLE_BATCH = 256
#: pymunk's collision slop [m]; its default (0.1) would be 10 cm in SI units
COLLISION_SLOP = 1e-4
#: the fields each obstacle type needs (``angle_deg`` of a rect is optional)
OBSTACLE_FIELDS = {"circle": ("center", "radius"), "rect": ("center", "size"),
                   "polygon": ("points",)}


def convex_pieces(points: Sequence[Sequence[float]]) -> list[list[tuple[float, float]]]:
    """A simple polygon's vertices [m] as convex pieces that tile it exactly.

    ``pymunk.Poly`` takes the convex hull of its vertices, so a concave obstacle (an L, a U) must
    be split, or the physics would fill the notch that the path planner walks into. Chipmunk's
    convex decomposition (``pymunk.autogeometry``) needs counter-clockwise vertices.
    """
    pts = [(float(x), float(y)) for x, y in points]
    twice_area = sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]))
    if twice_area < 0:
        pts.reverse()
    hulls = convex_decomposition(pts + [pts[0]], 0.0)
    return [[(v.x, v.y) for v in hull[:-1]] for hull in hulls]


def obstacle_shapes(body: pymunk.Body, obstacles: Sequence[dict]) -> list[pymunk.Shape]:
    """Static pymunk shapes for obstacle dicts (circle, rect, polygon; surface coordinates [m])."""
    shapes: list[pymunk.Shape] = []
    for i, ob in enumerate(obstacles):
        kind = ob.get("type")
        missing = [k for k in OBSTACLE_FIELDS.get(kind, ()) if k not in ob]
        if missing:
            raise ValueError(f"obstacles[{i}] (type {kind!r}) needs {missing}; the fields of a "
                             f"{kind} are {list(OBSTACLE_FIELDS[kind])}")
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
            shapes.extend(pymunk.Poly(body, piece) for piece in convex_pieces(ob["points"]))
        else:
            raise ValueError(f"obstacle type {kind!r} is not one of ['circle', 'rect', 'polygon']")
    for sh in shapes:
        sh.friction = 0.0
        sh.elasticity = 0.0
    return shapes


class World:
    """Robot + EDF + tether + obstacles on a ``Surface``; ``step`` advances one control period.

    ``rng`` draws the episode's physical randomness of the fidelity model: the wheels' servo
    gains (``servo.gain_mismatch``), the friction field over ``panel`` (``contact.mu_variation``)
    and the EDF's thrust ripple (``edf.ripple``, one draw per control period); without ``rng``
    those are off. ``hold(seconds)`` holds the robot in place (a hand on it) while the fan spins
    up: the fan and the clock run, the robot's bodies do not move.
    """

    def __init__(self, cfg: PhysicsConfig, surface: Surface, *, obstacles: Sequence[dict] = (),
                 tether: TetherBase | None = None, rng: np.random.Generator | None = None,
                 panel: tuple[float, float, float, float] | None = None) -> None:
        self.cfg = cfg
        self.surface = surface
        self.space = pymunk.Space()
        self.space.iterations = cfg.sim.solver_iterations
        self.space.collision_slop = COLLISION_SLOP
        self.space.gravity = surface.gravity_vector
        gains = (1.0, 1.0, 1.0, 1.0)
        mismatch = cfg.servo.gain_mismatch
        if rng is not None and mismatch > 0.0:
            gains = tuple(rng.uniform(1.0 - mismatch, 1.0 + mismatch, 4).tolist())
        self.robot = Robot(self.space, cfg.robot, cfg.sim, servo=cfg.servo, contact=cfg.contact,
                           wheel_gains=gains)
        self.friction_field: FrictionField | None = None
        if rng is not None and cfg.contact.mu_variation > 0.0 and panel is not None:
            self.friction_field = FrictionField(cfg.contact.mu_variation, cfg.contact.mu_length,
                                                panel, rng)
        self.edf = EDF(cfg.edf, cfg.sim.physics_dt)
        # thrust ripple: an Ornstein-Uhlenbeck state (unit variance), one step per control period
        self._rng = rng if cfg.edf.ripple > 0.0 else None
        rho = math.exp(-cfg.sim.control_dt / cfg.edf.ripple_tau)
        self._ripple_rho, self._ripple_kick = rho, math.sqrt(1.0 - rho * rho)
        self._ripple = float(rng.standard_normal()) if self._rng is not None else 0.0
        self._ripple_draws: list[float] = []  # standard-normal draws not yet used, last first
        self._ripple_size = cfg.edf.ripple  # [-]
        self.held_steps = 0  # control periods the robot is still held in place [-]
        self.obstacle_shapes = obstacle_shapes(self.space.static_body, obstacles)
        if self.obstacle_shapes:
            self.space.add(*self.obstacle_shapes)
        if getattr(surface, "kappa", 0.0):  # a cylinder: its skirt loss and chassis warp
            self._curve(cfg, surface)
        self.tether: TetherBase = tether if tether is not None else NoTether()
        self._substeps = cfg.sim.substeps
        self._cspace = space_handle(self.space)
        # constants of step() (the configs and the surface are frozen)
        m = cfg.robot.mass
        gx, gy = surface.gravity_vector
        self._mg = (m * gx, m * gy)  # in-plane weight [N]
        self._mg_normal = m * surface.g_normal  # weight pressing the robot on [N]
        # gravity as a function of the position, where it varies (a horizontal cylinder)
        self._gravity_at = surface.gravity_at if getattr(surface, "varies", False) else None
        # a tether whose pull acts through pymunk joints (the chain) must not be applied again
        self._apply_pull = getattr(self.tether, "applies_force", True)
        self.time = 0.0  # simulated time since reset [s]
        self._cold = True  # no solver warm start yet: the first step runs at start_iterations
        self.fault: str | None = None  # why stepping stopped (a non-finite input), if it did
        self.throttle_energy = 0.0  # EDF electrical energy since reset [J]

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state.pop("_cspace", None)  # a cffi pointer: rebuilt from the unpickled space
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._cspace = space_handle(self.space)

    # ------------------------------------------------------------------ lifecycle
    def reset(self, position: tuple[float, float], yaw: float, throttle: float) -> None:
        """Robot at rest at ``position`` [m], ``yaw`` [rad]; EDF steady at ``throttle`` [0-1]."""
        self.robot.reset(position, yaw)
        # gravity where the robot is (set before the tether's reset: the chain's links feel it)
        if self._gravity_at is not None:
            gx, gy, g_normal = self._local_gravity(*position)
        else:
            (gx, gy), g_normal = self.surface.gravity_vector, self.surface.g_normal
        self.edf.reset(throttle)
        self._cold = True  # the next control step runs at sim.start_iterations
        self.time = 0.0
        self.fault = None
        self.throttle_energy = 0.0
        self.held_steps = 0
        self.tether.reset(self)
        self._friction_pose = (math.inf, math.inf, math.inf)  # no lookup yet
        self._update_friction()
        # wheel loads and friction limits of the resting robot, so readings at reset are real
        m = self.cfg.robot.mass
        px, py = self.tether.pull
        n = self.edf.force + m * g_normal - self.tether.normal_pull
        self.robot.pre_step(n, (m * gx + px, m * gy + py))

    def hold(self, seconds: float) -> None:
        """Hold the robot in place for the next ``seconds`` [s] (whole control periods)."""
        self.held_steps = int(round(seconds / self.cfg.sim.control_dt))

    @property
    def held(self) -> bool:
        """True while the robot is held in place (the spin-up of ``hold``)."""
        return self.held_steps > 0

    def _update_friction(self) -> None:
        """The friction field's value under each wheel, for the next control period."""
        field = self.friction_field
        if field is None:
            return
        x, y = self.robot.position
        yaw = self.robot.yaw
        lx, ly, lyaw = self._friction_pose
        if abs(x - lx) + abs(y - ly) < field.cell / 4 and abs(yaw - lyaw) < FRICTION_YAW_STEP:
            return  # still within a quarter cell of the last lookup: the same grid points
        self._friction_pose = (x, y, yaw)
        c, s = math.cos(yaw), math.sin(yaw)
        scale = self.robot.mu_scale
        at = field.at
        i = 0
        for ox, oy in self.robot.wheel_offsets:
            scale[i] = at(x + c * ox - s * oy, y + s * ox + c * oy)
            i += 1

    def _step_held(self, throttle: float) -> None:
        """A control period of the spin-up: the fan and the clock run, the robot is held."""
        edf = self.edf
        dt = self.cfg.sim.physics_dt
        for _ in range(self._substeps):
            edf.step(throttle)
        edf_cfg = self.cfg.edf
        self.throttle_energy += self._substeps * dt * edf.power(edf_cfg.power_max,
                                                                edf_cfg.power_exponent)
        # what the surface would have to give without the hand [N] (info's normal force); the
        # weight pressing on is the local one (a cylinder's at the robot, set at reset)
        self.robot.normal_force = edf.force + self._mg_normal - self.tether.normal_pull
        self.held_steps -= 1
        self.time += self.cfg.sim.control_dt

    def step(self, left: float, right: float, throttle: float) -> None:
        """Advance one control period with wheel commands (fractions of max speed) and throttle."""
        if self._rng is not None:  # thrust ripple, once per control period
            draws = self._ripple_draws
            if not draws:  # drawn RIPPLE_BATCH at a time: one generator call, not one a step
                draws.extend(reversed(self._rng.standard_normal(RIPPLE_BATCH).tolist()))
            self._ripple = self._ripple_rho * self._ripple + self._ripple_kick * draws.pop()
            self.edf.gain = 1.0 + self._ripple_size * self._ripple
        if self.held_steps > 0:
            self._step_held(throttle)
            return
        robot, edf, tether = self.robot, self.edf, self.tether
        robot.command(left, right)
        robot.control_update()
        sim = self.cfg.sim
        dt = sim.physics_dt
        mgx, mgy = self._mg
        mg_normal = self._mg_normal
        space, cspace = self.space, self._cspace
        edf_step, tether_update, pre_step = edf.step, tether.update, robot.pre_step
        apply_force = robot.apply_force_at_world_point
        space_step = _space_step
        apply_pull = self._apply_pull
        fast = not space_needs_wrapper(space)
        energy = None  # EDF energy per physics step: the throttle is the same in each [J]
        total_energy = self.throttle_energy  # [J]
        isfinite = math.isfinite
        if self._cold:  # no warm start yet: converge the resting contact forces first
            space.iterations = sim.start_iterations
        gravity_at = self._gravity_at
        m = self.cfg.robot.mass  # [kg]
        for _ in range(self._substeps):
            if gravity_at is not None:  # the inclination varies: gravity at the robot's centre
                x, y = robot.position  # (= _local_gravity, inlined)
                gx, gy, gn = gravity_at(x, y)
                _set_gravity(cspace, (gx, gy))
                mgx = m * gx
                mgy = m * gy
                mg_normal = m * gn
            f_va = edf_step(throttle)  # = edf.force
            tether_update(self, dt)
            n = f_va + mg_normal - tether.normal_pull
            px, py = tether.pull
            if not isfinite(n + px + py):
                # Chipmunk aborts the process on a non-finite force: stop before feeding it one
                self.fault = f"non-finite force (normal {n!r} N, tether {(px, py)!r} N)"
                break
            pre_step(n, (mgx + px, mgy + py))
            if apply_pull and (px or py):
                apply_force((px, py), tether.point)
            if fast:
                space_step(cspace, dt)
            else:
                space.step(dt)
                fast = not space_needs_wrapper(space)
            if energy is None:
                edf_cfg = self.cfg.edf
                energy = edf.power(edf_cfg.power_max, edf_cfg.power_exponent) * dt
            total_energy += energy
        self.throttle_energy = total_energy
        self.time += sim.control_dt
        if self.friction_field is not None:
            self._update_friction()
        if self._cold:
            space.iterations = sim.solver_iterations
            self._cold = False

    # ------------------------------------------------------------------ readings
    @property
    def normal_force(self) -> float:
        """Total normal force on the wheels [N] (last physics step)."""
        return self.robot.normal_force

    def penetration(self) -> float:
        """Deepest overlap of the robot's footprint with an obstacle [m] (0 without obstacles)."""
        if not self.obstacle_shapes:
            return 0.0
        deepest = 0.0
        for hit in self.space.shape_query(self.robot.shape):  # only overlapping shapes
            if hit.shape in self.obstacle_shapes:
                for p in hit.contact_point_set.points:  # the sign convention varies: use |d|
                    deepest = max(deepest, abs(p.distance))
        return deepest

    @property
    def detached(self) -> bool:
        """True when the normal force is not positive."""
        return self.robot.normal_force <= 0.0

    # ------------------------------------------------------------------ curved surfaces
    def _curve(self, cfg: PhysicsConfig, surface) -> None:
        """A cylinder's changes to the flat panel's world (module docstring): the EDF rebuilt
        with its force times the skirt factor, and the chassis warp as the robot's load model."""
        from vortex_env.config import replace
        from vortex_env.physics.curved import ChassisWarp, adhesion_factor

        curv = cfg.curvature
        factor = adhesion_factor(surface.radius, curv.skirt_half_width, curv.skirt_gap)  # [-]
        self.edf = EDF(replace(cfg.edf, f_max=cfg.edf.f_max * factor), cfg.sim.physics_dt)
        self.robot.load_model = ChassisWarp(surface.kappa, surface.axis_angle, cfg.robot.wheel_a,
                                            cfg.robot.wheel_b, curv.wheel_stiffness)

    def _local_gravity(self, x: float, y: float) -> tuple[float, float, float]:
        """Gravity at the robot's centre ``(x, y)`` [m] on a surface whose inclination varies:
        sets the space's in-plane gravity and the weights ``step`` uses [N]; returns
        ``(g_x, g_y, g_n)`` [m/s^2]."""
        g = self._gravity_at(x, y)
        gx, gy, gn = g
        m = self.cfg.robot.mass
        _set_gravity(self._cspace, (gx, gy))
        self._mg = (m * gx, m * gy)
        self._mg_normal = m * gn
        return g
