"""The robot's rigid bodies and joints in pymunk, and the readings of its chassis.

Design (top-down friction the way pymunk's ``examples/tank.py`` does it, per wheel):

* one dynamic chassis body with a box shape for collisions with obstacles, and one small dynamic
  body per wheel (``wheel_mass``, part of the total mass) pinned rigidly to the chassis at the
  wheel's contact point ``(+-a, +-b)``; chassis mass and inertia are reduced so that the assembly
  has the robot's total mass and yaw inertia;
* one kinematic *control body* per wheel, whose velocity is that wheel's commanded ground
  velocity, ``v_i * heading`` (its servo's speed times the unit heading vector), plus its
  lateral creep (below);
* one friction ``PivotJoint`` per wheel between the wheel body and its control body, both
  anchored at the bodies' origins, with ``max_bias = 0`` (velocity only) and ``max_force`` = the
  wheel's Coulomb limit ``mu N_i``. The control body never rotates and its anchor is its origin,
  so its position does not matter: the joint drives the wheel's velocity towards the commanded
  one.

Why a body per wheel: a friction pivot anchored at an off-centre point of the chassis has a
non-isotropic effective mass (the lever arm couples rotation), and pymunk clamps the accumulated
impulse along that mass-weighted direction, not along the slip: four such joints on one body slide
down a wall ~19 % too fast. The pivot at a wheel body's centre is isotropic, so the clamp is true
Coulomb friction.

Body frame: x forward, y to the left. Left wheels at ``y = +b``, right wheels at ``y = -b``.

Speed: the per-physics-step code reads and drives the bodies through pymunk's cffi ``lib`` on
their C handles (:mod:`vortex_env.physics.chipmunk`: the same doubles as pymunk's properties, a
fraction of their cost). Other modules read the chassis through the methods here (``state``,
``local_to_world``, ``velocity_at_world_point``, ``apply_force_at_world_point``), never through
its handles.
"""

from __future__ import annotations

import math

import pymunk

from vortex_env.config import RobotConfig
from vortex_env.physics.chipmunk import body_handle, constraint_handle, cp

#: wheel contact points in the body frame, as (sign_x, sign_y): FL, FR, RL, RR
WHEEL_SIGNS = ((1, 1), (1, -1), (-1, 1), (-1, -1))

#: the attributes holding cffi pointers, rebuilt after unpickling
_C_HANDLES = ("_cbody", "_ccontrols", "_cjoints")

# the Chipmunk calls of the readings, bound once
_get_position = cp.cpBodyGetPosition
_get_angle = cp.cpBodyGetAngle
_get_velocity = cp.cpBodyGetVelocity
_get_angular_velocity = cp.cpBodyGetAngularVelocity
_local_to_world = cp.cpBodyLocalToWorld
_velocity_at_world_point = cp.cpBodyGetVelocityAtWorldPoint
_apply_force_at_world_point = cp.cpBodyApplyForceAtWorldPoint


class RobotBodies:
    """The chassis, its four wheel bodies, their control bodies and joints, added to ``space``
    (the friction joints start with no force limit: ``Robot.pre_step`` sets it)."""

    def __init__(self, space: pymunk.Space, cfg: RobotConfig) -> None:
        a, b = cfg.wheel_a, cfg.wheel_b
        mw = cfg.wheel_mass
        self.body = pymunk.Body(cfg.mass - 4 * mw, cfg.inertia - 4 * mw * (a * a + b * b))
        half_l, half_w = cfg.length / 2, cfg.width / 2
        self.shape = pymunk.Poly(
            self.body, [(half_l, half_w), (-half_l, half_w), (-half_l, -half_w), (half_l, -half_w)]
        )
        self.shape.friction = 0.0  # wheel friction is the joints' job; collisions are smooth
        self.shape.elasticity = 0.0
        # one kinematic control body per wheel: its velocity is that wheel's ground velocity
        self.controls = [pymunk.Body(body_type=pymunk.Body.KINEMATIC) for _ in WHEEL_SIGNS]
        self.wheel_offsets = tuple((sx * a, sy * b) for sx, sy in WHEEL_SIGNS)  # [m] body frame
        self.wheels: list[pymunk.Body] = []
        self.joints: list[pymunk.PivotJoint] = []  # friction joints, FL FR RL RR
        pins = []
        for (sx, sy), control in zip(WHEEL_SIGNS, self.controls):
            # a disc, free to spin on its pivot, so its own inertia is not part of the yaw inertia
            wheel = pymunk.Body(mw, mw * cfg.wheel_radius**2 / 2)
            pins.append(pymunk.PivotJoint(self.body, wheel, (sx * a, sy * b), (0.0, 0.0)))
            joint = pymunk.PivotJoint(wheel, control, (0.0, 0.0), (0.0, 0.0))
            joint.max_bias = 0.0
            joint.max_force = 0.0
            self.wheels.append(wheel)
            self.joints.append(joint)
        space.add(self.body, self.shape, *self.controls, *self.wheels, *pins, *self.joints)
        self._bind()

    def _bind(self) -> None:
        """The C handles the per-physics-step code uses (see the module docstring)."""
        self._cbody = body_handle(self.body)
        self._ccontrols = tuple(map(body_handle, self.controls))
        self._cjoints = tuple(map(constraint_handle, self.joints))

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        for key in _C_HANDLES:  # cffi pointers do not pickle; pymunk's objects do
            state.pop(key, None)
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._bind()

    def place(self, position: tuple[float, float], yaw: float) -> None:
        """Put every body at rest at ``position`` [m], ``yaw`` [rad]."""
        self.body.position = position
        self.body.angle = yaw
        self.body.velocity = (0.0, 0.0)
        self.body.angular_velocity = 0.0
        c, s = math.cos(yaw), math.sin(yaw)
        for wheel, (ox, oy) in zip(self.wheels, self.wheel_offsets):
            wheel.position = (position[0] + c * ox - s * oy, position[1] + s * ox + c * oy)
            wheel.angle = yaw
            wheel.velocity = (0.0, 0.0)
            wheel.angular_velocity = 0.0
        for c in self.controls:
            c.position = position
            c.velocity = (0.0, 0.0)

    # ------------------------------------------------------------------ readings
    def state(self) -> tuple[float, float, float, float, float, float]:
        """The chassis' true ``(x [m], y [m], yaw [rad], vx [m/s], vy [m/s], yaw rate
        [rad/s])``, surface frame, yaw unwrapped (one read of each from Chipmunk)."""
        cbody = self._cbody
        p = _get_position(cbody)
        v = _get_velocity(cbody)
        return (p.x, p.y, _get_angle(cbody), v.x, v.y, _get_angular_velocity(cbody))

    @property
    def position(self) -> tuple[float, float]:
        """Robot centre in surface coordinates [m]."""
        p = _get_position(self._cbody)
        return (p.x, p.y)

    @property
    def yaw(self) -> float:
        """Heading in the surface plane [rad] (unwrapped: the accumulated net yaw)."""
        return _get_angle(self._cbody)

    def forward_speed(self) -> float:
        """Signed speed along the heading [m/s]."""
        v = _get_velocity(self._cbody)
        a = _get_angle(self._cbody)
        return v.x * math.cos(a) + v.y * math.sin(a)

    def local_to_world(self, point: tuple[float, float]) -> tuple[float, float]:
        """A point of the chassis, body frame [m], in surface coordinates [m]."""
        p = _local_to_world(self._cbody, point)
        return (p.x, p.y)

    def velocity_at_world_point(self, point: tuple[float, float]) -> tuple[float, float]:
        """The chassis' velocity [m/s] at ``point`` (surface coordinates [m])."""
        v = _velocity_at_world_point(self._cbody, point)
        return (v.x, v.y)

    def apply_force_at_world_point(self, force: tuple[float, float],
                                   point: tuple[float, float]) -> None:
        """Add ``force`` [N] (surface frame) at ``point`` [m] to the chassis for the next
        physics step."""
        _apply_force_at_world_point(self._cbody, force, point)
