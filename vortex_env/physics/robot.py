"""The skid-steer robot in pymunk (SPEC §3): its servos, wheel loads and Coulomb friction, lift
and detach, on the bodies and joints of :class:`~vortex_env.physics.robot_bodies.RobotBodies`
(how the assembly is built, and why a body per wheel, is told there).

Servos (``ServoConfig``): each wheel's servo follows its side's command, quantised to the speed
resolution, zeroed in the dead band and multiplied by the wheel's gain (``wheel_gains``: radius
tolerance and calibration), through a first-order lag ``servo_tau``; with a finite
``stall_torque`` its target is limited by the torque-speed line, the torque being the wheel's
friction impulse of the last physics step times the wheel radius over the step. The torque
limit, the creep's slip angle and the d'Alembert force vary slowly: ``control_update`` sets them
once per control period, before its physics steps.

Creep (``ContactConfig.cornering_stiffness``): a rolling wheel under a side load drifts sideways
at the slip angle ``beta = F_y / (C N)`` (F_y the external in-plane force's body-y part, N the
total normal force: each wheel's share of both is its load's share), so its control body also
moves at ``beta |v_i|`` along the body's y axis. A wheel at rest does not creep.

The solver then gives: sticking with zero command while ``mu_s N`` exceeds the in-plane load,
sliding at ``g sin(alpha) - mu_k N / m`` otherwise, and the skid-steer turning slip. A wheel whose
slip speed is below ``stick_speed`` gets the static limit ``mu_s N_i``; a sticking wheel breaks away
(to the sliding limit ``mu_k N_i``) only when it slips *and* its last impulse used up the static
limit, so the solver's start-up transient cannot tip a held robot into sliding (the first control
step after a reset also runs at ``sim.start_iterations``, see ``World.step``). The switch to the
sliding limit takes effect one physics step after the slip starts: a kicked robot that re-sticks
stops ~10-15 % short of ``v^2 / (2 a)`` at the default 5 ms step (less at smaller steps). With 10
solver iterations a sudden load on a settled robot is held up to ~80-85 % of ``mu_s N`` before
it slips (95 % at 100): static friction is a little weak under shocks, exact under slow loads.

Normal loads: ``N = F_VA + m g cos(alpha) - F_pull`` in total (F_pull: tether pull away from the
surface), each wheel ``N/4`` plus the load transfer of the in-plane forces acting at the
centre-of-mass height ``h`` (gravity's in-plane part and the tether's in-plane pull): a force
``(F_x, F_y)`` in the body frame moves ``F_x h / (4 a)`` onto each front wheel (off each rear
one) and ``F_y h / (4 b)`` onto each left wheel. With ``robot.inertial_load_transfer`` the
chassis' own acceleration counts too, as the d'Alembert force ``-m a`` at the CM height (``a``
from the velocity change over the last control period, through the pitch lag ``pitch_tau``):
the ceiling sawtooth's start-stop peaks of ~2 m/s^2 move ~14 % of a wheel's load. A wheel with
``N_i <= 0`` has lifted and carries no friction; its negative load is not moved onto the others
(tipping is not modelled), so their limits then sum to more than ``mu N``: this happens only
below ``N = m g h / a`` (9.6 N on a wall), far under the 36 N that holds the robot at all.
``N <= 0`` means the robot is off the surface (``detached``).

Speed: ``pre_step`` runs at every physics step, so it talks to Chipmunk through pymunk's cffi
``lib`` on the bodies' and joints' C handles (:mod:`vortex_env.physics.chipmunk`).
"""

from __future__ import annotations

import math

import pymunk

from vortex_env.config import ContactConfig, RobotConfig, ServoConfig, SimConfig
from vortex_env.physics.chipmunk import cp
from vortex_env.physics.robot_bodies import WHEEL_SIGNS, RobotBodies

__all__ = ["SATURATION", "WHEEL_SIGNS", "Robot"]

#: fraction of the static limit a wheel's last impulse must reach for it to break away [-]
SATURATION = 0.999

# the Chipmunk calls of the per-physics-step code, bound once
_get_angle = cp.cpBodyGetAngle
_get_velocity = cp.cpBodyGetVelocity
_get_angular_velocity = cp.cpBodyGetAngularVelocity
_set_velocity = cp.cpBodySetVelocity
_set_max_force = cp.cpConstraintSetMaxForce
_get_impulse = cp.cpConstraintGetImpulse
_cos, _sin = math.cos, math.sin


def _limit(target: float, lim: float) -> float:
    """``target`` [m/s] clipped to ``[-lim, lim]`` (``lim`` < 0 counts as 0)."""
    if lim < 0.0:
        lim = 0.0
    if target > lim:
        return lim
    return -lim if target < -lim else target


class Robot(RobotBodies):
    """The robot in ``space``: its bodies and joints (:class:`RobotBodies`), servo and wheel-load
    state."""

    def __init__(self, space: pymunk.Space, cfg: RobotConfig, sim: SimConfig,
                 position: tuple[float, float] = (0.0, 0.0), yaw: float = 0.0, *,
                 servo: ServoConfig | None = None, contact: ContactConfig | None = None,
                 wheel_gains: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)) -> None:
        self.cfg = cfg
        self.servo = servo = servo if servo is not None else ServoConfig.off()
        self.contact = contact = contact if contact is not None else ContactConfig.off()
        self.dt = sim.physics_dt  # physics step [s]
        self._servo_alpha = 1.0 - math.exp(-self.dt / cfg.servo_tau) if cfg.servo_tau > 0 else 1.0
        super().__init__(space, cfg)
        a, b = cfg.wheel_a, cfg.wheel_b
        self._max_force = [0.0, 0.0, 0.0, 0.0]  # the friction joints' max_force, as last set [N]
        # constants of pre_step (the config is frozen)
        self._a, self._b = a, b  # [m]
        self._four_a = 4.0 * a  # [m]
        self._four_b = 4.0 * b  # [m]
        self._com_height = cfg.com_height  # [m]
        self._mass = cfg.mass if cfg.inertial_load_transfer else 0.0  # d'Alembert mass [kg]
        self._control_dt = sim.control_dt  # [s]
        self._pitch_alpha = 1.0 - math.exp(-sim.control_dt / cfg.pitch_tau)  # [-]
        self._mu_static, self._mu_kinetic = cfg.mu_static, cfg.mu_kinetic  # [-]
        self._stick2 = cfg.stick_speed * cfg.stick_speed  # [m^2/s^2]
        # servo model (ServoConfig): per-wheel gains, quantum, dead band, torque-speed line
        if len(wheel_gains) != 4 or not all(0.0 < g < 10.0 for g in wheel_gains):
            raise ValueError(f"wheel_gains={wheel_gains!r} must be 4 gains in (0, 10)")
        self.wheel_gains = tuple(float(g) for g in wheel_gains)  # [-] FL FR RL RR
        self._quantum = servo.speed_quantum  # [m/s]
        self._dead_band = servo.dead_band  # [m/s]
        # torque-speed line: |v| <= v0 - (v0 r / (stall dt)) * impulse; inf stall: no limit
        self._torque_limited = servo.stall_torque != math.inf
        self._no_load_speed = servo.no_load_speed  # [m/s]
        self._droop = (servo.no_load_speed * cfg.wheel_radius / (servo.stall_torque * self.dt)
                       if self._torque_limited else 0.0)  # [m/s per N s of impulse]
        # lateral creep: slip angle = side force / (cornering_stiffness N) [1/N]
        self._creep = 1.0 / contact.cornering_stiffness  # 0.0 for inf: no creep
        #: per-wheel multiplier of mu (the friction field at the wheel), set by the world [-]
        self.mu_scale = [1.0, 1.0, 1.0, 1.0]
        self.wheel_loads = [0.0, 0.0, 0.0, 0.0]  # normal load N_i per wheel, FL FR RL RR [N]
        self.wheel_sliding = [False] * 4
        self.normal_force = 0.0  # total normal force N [N]
        # a curved surface's correction of the loads, (yaw, n_fl, n_fr, n_rl, n_rr) -> loads
        # (curved.ChassisWarp, set by World on a cylinder); None on a flat panel
        self.load_model = None
        self.reset(position, yaw)

    # ------------------------------------------------------------------ state
    def reset(self, position: tuple[float, float], yaw: float) -> None:
        """Place the robot at rest, servos stopped."""
        self.place(position, yaw)
        self.cmd_left = self.cmd_right = 0.0  # commanded wheel ground speeds [m/s]
        self.targets = [0.0, 0.0, 0.0, 0.0]  # each servo's target speed [m/s] FL FR RL RR
        self.v_wheels = [0.0, 0.0, 0.0, 0.0]  # servo (actual) wheel ground speeds [m/s]
        self._v_prev = (0.0, 0.0)  # chassis velocity at the last control update [m/s]
        self._inertial = (0.0, 0.0)  # filtered d'Alembert force -m a, world frame [N]
        self._limited = (0.0, 0.0, 0.0, 0.0)  # the servo targets after the torque limit [m/s]
        self._beta = 0.0  # creep slip angle [rad]
        self._inplane = (0.0, 0.0)  # in-plane force of the last physics step, world [N]
        self.wheel_sliding = [False] * 4

    def command(self, left: float, right: float) -> None:
        """Wheel-speed commands as fractions of the maximum wheel speed, clipped to [-1, 1]."""
        vmax = self.cfg.max_wheel_speed
        # = max(-1.0, min(1.0, x)) (the same result, NaN included), without the builtins
        left = left if left < 1.0 else 1.0
        right = right if right < 1.0 else 1.0
        self.cmd_left = cl = (left if left > -1.0 else -1.0) * vmax
        self.cmd_right = cr = (right if right > -1.0 else -1.0) * vmax
        q, dead = self._quantum, self._dead_band
        if q:  # the servo's speed resolution
            cl, cr = round(cl / q) * q, round(cr / q) * q
        if dead:
            cl = 0.0 if -dead < cl < dead else cl
            cr = 0.0 if -dead < cr < dead else cr
        g0, g1, g2, g3 = self.wheel_gains
        t = self.targets
        t[0], t[1], t[2], t[3] = cl * g0, cr * g1, cl * g2, cr * g3
        self._limited = (t[0], t[1], t[2], t[3])  # control_update applies the torque limit

    @property
    def v_left(self) -> float:
        """Mean ground speed of the left wheels' servos [m/s]."""
        return 0.5 * (self.v_wheels[0] + self.v_wheels[2])

    @property
    def v_right(self) -> float:
        """Mean ground speed of the right wheels' servos [m/s]."""
        return 0.5 * (self.v_wheels[1] + self.v_wheels[3])

    @property
    def lifted(self) -> list[bool]:
        """Per wheel (FL, FR, RL, RR): True where ``N_i <= 0``."""
        return [n <= 0.0 for n in self.wheel_loads]

    @property
    def detached(self) -> bool:
        """True when the total normal force is not positive: the robot is off the surface."""
        return self.normal_force <= 0.0

    # ------------------------------------------------------------------ physics step
    def control_update(self) -> None:
        """Once per control period, before its physics steps: what varies slowly enough.

        * the torque-speed line: each servo's target limited by its wheel's friction impulse of
          the last physics step (skipped where ``max_force dt``, the impulse's bound, cannot
          make the limit bind);
        * the creep's slip angle ``beta = F_y / (C N)`` from the last physics step's in-plane
          force and normal force;
        * the d'Alembert force ``-m a``, ``a`` the chassis' velocity change over the last
          control period, through the pitch lag ``robot.pitch_tau`` (a first-order filter
          sampled at the control period: the solver's velocity steps are impulsive, a real
          chassis' load shift is not).
        """
        t0, t1, t2, t3 = self.targets
        if self._torque_limited:
            v0, droop, dt = self._no_load_speed, self._droop, self.dt
            mf, cjoints = self._max_force, self._cjoints
            if not -v0 + droop * mf[0] * dt < t0 < v0 - droop * mf[0] * dt:
                t0 = _limit(t0, v0 - droop * _get_impulse(cjoints[0]))
            if not -v0 + droop * mf[1] * dt < t1 < v0 - droop * mf[1] * dt:
                t1 = _limit(t1, v0 - droop * _get_impulse(cjoints[1]))
            if not -v0 + droop * mf[2] * dt < t2 < v0 - droop * mf[2] * dt:
                t2 = _limit(t2, v0 - droop * _get_impulse(cjoints[2]))
            if not -v0 + droop * mf[3] * dt < t3 < v0 - droop * mf[3] * dt:
                t3 = _limit(t3, v0 - droop * _get_impulse(cjoints[3]))
        self._limited = (t0, t1, t2, t3)
        n = self.normal_force
        if self._creep and n > 0.0:
            fx_w, fy_w = self._inplane
            angle = _get_angle(self._cbody)
            self._beta = self._creep * (-_sin(angle) * fx_w + _cos(angle) * fy_w) / n
        else:
            self._beta = 0.0
        if self._mass:
            vel = _get_velocity(self._cbody)
            vx, vy = vel.x, vel.y
            px, py = self._v_prev
            k = self._mass / self._control_dt
            ix, iy = self._inertial
            f = self._pitch_alpha
            self._inertial = (ix + (-k * (vx - px) - ix) * f, iy + (-k * (vy - py) - iy) * f)
            self._v_prev = (vx, vy)

    def pre_step(self, normal_force: float, inplane_force: tuple[float, float]) -> None:
        """Set servo speeds, wheel loads and friction limits for the next physics step.

        Args:
            normal_force: total normal force N pressing the wheels on [N].
            inplane_force: in-plane external force acting at the CM height, world frame [N]
                (gravity's in-plane part plus the tether's in-plane pull), for load transfer
                and creep.
        """
        # Speed: this runs 4 times per env step. The constants are the instance's (set in
        # __init__), the cffi functions module globals, and the four wheels written out.
        alpha = self._servo_alpha
        v = self.v_wheels
        cjoints = self._cjoints
        t0, t1, t2, t3 = self._limited
        v0 = v[0] + (t0 - v[0]) * alpha
        v1 = v[1] + (t1 - v[1]) * alpha
        v2 = v[2] + (t2 - v[2]) * alpha
        v3 = v[3] + (t3 - v[3]) * alpha
        v[0], v[1], v[2], v[3] = v0, v1, v2, v3
        cbody = self._cbody
        angle = _get_angle(cbody)
        c = _cos(angle)
        s = _sin(angle)
        fx_w, fy_w = inplane_force
        self._inplane = inplane_force
        vel = _get_velocity(cbody)
        vx = vel.x
        vy = vel.y
        if self._mass:  # d'Alembert: -m a at the CM height, as of the last control period
            ix, iy = self._inertial
            fx_w += ix
            fy_w += iy
        fx = c * fx_w + s * fy_w  # body frame
        fy = -s * fx_w + c * fy_w
        beta = self._beta  # lateral creep: body-y velocity beta |v_i|, beta the slip angle
        if beta:
            c0, c1, c2, c3 = beta * abs(v0), beta * abs(v1), beta * abs(v2), beta * abs(v3)
            g = ((v0 * c - c0 * s, v0 * s + c0 * c), (v1 * c - c1 * s, v1 * s + c1 * c),
                 (v2 * c - c2 * s, v2 * s + c2 * c), (v3 * c - c3 * s, v3 * s + c3 * c))
        else:
            g = ((v0 * c, v0 * s), (v1 * c, v1 * s), (v2 * c, v2 * s), (v3 * c, v3 * s))
        cc = self._ccontrols
        _set_velocity(cc[0], g[0])
        _set_velocity(cc[1], g[1])
        _set_velocity(cc[2], g[2])
        _set_velocity(cc[3], g[3])
        self.normal_force = normal_force
        loads = self.wheel_loads
        max_force = self._max_force
        if not normal_force > 0.0:  # off the surface: no load, no friction on any wheel
            for i in range(4):
                loads[i] = 0.0
                if max_force[i] != 0.0:
                    max_force[i] = 0.0
                    _set_max_force(cjoints[i], 0.0)
            return
        h = self._com_height
        dx = fx * h / self._four_a
        dy = fy * h / self._four_b
        base = normal_force / 4.0
        w = _get_angular_velocity(cbody)
        # per wheel (FL FR RL RR, at (+-a, +-b)): load base +- dx +- dy; slip = the chassis'
        # velocity at the contact point, offset R(psi) (+-a, +-b) from the centre, minus the
        # wheel's commanded ground velocity
        a = self._a
        b = self._b
        ca = c * a
        sa = s * a
        cb = c * b
        sb = s * b
        sx = vx - w * (sa + cb) - g[0][0]
        sy = vy + w * (ca - sb) - g[0][1]
        slip_fl = sx * sx + sy * sy
        sx = vx - w * (sa - cb) - g[1][0]
        sy = vy + w * (ca + sb) - g[1][1]
        slip_fr = sx * sx + sy * sy
        sx = vx - w * (-sa + cb) - g[2][0]
        sy = vy + w * (-ca - sb) - g[2][1]
        slip_rl = sx * sx + sy * sy
        sx = vx - w * (-sa - cb) - g[3][0]
        sy = vy + w * (-ca + sb) - g[3][1]
        slip_rr = sx * sx + sy * sy
        loads[0] = n_fl = base + dx + dy
        loads[1] = n_fr = base + dx - dy
        loads[2] = n_rl = base - dx + dy
        loads[3] = n_rr = base - dx - dy
        if self.load_model is not None:  # a cylinder: the rigid chassis' warp (curved.py)
            n_fl, n_fr, n_rl, n_rr = loads[:] = self.load_model(angle, n_fl, n_fr, n_rl, n_rr)
        sliding_flags = self.wheel_sliding
        stick2 = self._stick2
        mu_s = self._mu_static
        mu_k = self._mu_kinetic
        mu_scale = self.mu_scale
        i = -1
        for n_i, slip2 in ((n_fl, slip_fl), (n_fr, slip_fr), (n_rl, slip_rl), (n_rr, slip_rr)):
            i += 1
            if n_i <= 0.0:  # lifted: no friction
                if max_force[i] != 0.0:
                    max_force[i] = 0.0
                    _set_max_force(cjoints[i], 0.0)
                continue
            slipping = slip2 > stick2
            if slipping and not sliding_flags[i]:
                # break away only where static friction was used up in the last step
                cap = max_force[i] * self.dt
                slipping = cap <= 0.0 or _get_impulse(cjoints[i]) >= SATURATION * cap
            sliding_flags[i] = slipping
            f = (mu_k if slipping else mu_s) * n_i * mu_scale[i]
            if f != max_force[i]:
                max_force[i] = f
                _set_max_force(cjoints[i], f)

    # ------------------------------------------------------------------ readings
    @property
    def n_lifted(self) -> int:
        """How many wheels have lifted (``N_i <= 0``)."""
        n_fl, n_fr, n_rl, n_rr = self.wheel_loads
        return (n_fl <= 0.0) + (n_fr <= 0.0) + (n_rl <= 0.0) + (n_rr <= 0.0)
