"""The lumped tether model (SPEC §4): the cable's effect on the robot as one force per physics step.

With the catenary helpers it needs. Pure ``math``, no numpy: the update runs at every physics step
(it reads the robot's attachment point and its velocity through ``Robot``'s methods, and the
Newton loop of :func:`catenary_parameter` has :func:`_log_sinhc` and :func:`langevin` inlined).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from vortex_env.config import TetherConfig
from vortex_env.physics.tether_base import G_NORMAL_EPS, TetherBase, ceiling_normal_pull

if TYPE_CHECKING:  # type hints only: avoids an import cycle with world.py
    from vortex_env.physics.world import World

#: the catenary is solved for a chord no longer than ``(1 - TAUT_SLACK) * length``; closer to taut
#: the sag tension (which diverges at zero slack) is held at that value and the spring takes over
#: beyond the length. At 1e-3 the sag tension's own stiffness there is of the order of the spring's
#: (a 3 m cable across a wall: ~11 N, ~2 kN/m) [-]
TAUT_SLACK = 1e-3

#: a horizontal span below this is the vertical U-loop limit of the catenary [m]
SPAN_EPS = 1e-9

#: below this catenary parameter u = h / (2a) the series forms are used (no cancellation) [-]
SERIES_U = 0.05

#: Newton on the catenary parameter: relative step tolerance and iteration cap [-]
NEWTON_TOL = 1e-12
NEWTON_ITERATIONS = 60

#: the catenary force is re-solved only once the attachment point has moved this far [m]
CATENARY_CACHE_DISTANCE = 1e-4

_ZERO = (0.0, 0.0)

#: fraction of the lying cable length whose Coulomb friction the moving robot feels [-]
#: (power balance: the cable's points move on average at half the robot's speed, see LumpedTether)
DRAG_LENGTH_FRACTION = 0.5


def _log_sinhc(u: float) -> float:
    """``ln(sinh(u) / u)`` for ``u > 0``, accurate for small and large ``u``."""
    if u < SERIES_U:
        u2 = u * u
        # sinh(u)/u - 1 = u^2/6 + u^4/120 + u^6/5040 + u^8/362880 + u^10/39916800
        s = u2 / 6.0 * (1.0 + u2 / 20.0 * (1.0 + u2 / 42.0 * (1.0 + u2 / 72.0 * (1.0 + u2 / 110))))
        return math.log1p(s)
    return u + math.log1p(-math.exp(-2.0 * u)) - math.log(2.0 * u)


def langevin(u: float) -> float:
    """``coth(u) - 1/u`` (the derivative of ``ln(sinh(u)/u)``), 1 for ``u = inf``."""
    if u < SERIES_U:
        u2 = u * u
        # u/3 - u^3/45 + 2u^5/945 - u^7/4725
        return u / 3.0 * (1.0 - u2 / 15.0 * (1.0 - 2.0 * u2 / 21.0 * (1.0 - u2 / 10.0)))
    if math.isinf(u):
        return 1.0
    return 1.0 / math.tanh(u) - 1.0 / u


def catenary_parameter(h: float, v: float, length: float, u_start: float = 0.0) -> float:
    """The catenary parameter ``u = h / (2a)`` of a cable between two points.

    ``h > 0`` is the horizontal span [m], ``v`` the height difference [m], ``length`` the cable
    length [m], with ``h^2 + v^2 < length^2``. Solves ``sqrt(length^2 - v^2) = 2 a sinh(h / (2a))``,
    i.e. ``ln(sinh(u)/u) = ln(r)`` with ``r = sqrt(length^2 - v^2) / h > 1``, by Newton: the left
    side is convex and increasing in ``u`` (its derivative is :func:`langevin`), so Newton converges
    from any start. ``u_start`` > 0 warm-starts it (the previous solution).
    """
    q = math.sqrt(max(0.0, length * length - v * v))
    # r - 1 without cancellation: (l^2 - v^2 - h^2) / (h (q + h))
    rm1 = (length * length - v * v - h * h) / (h * (q + h))
    target = math.log1p(rm1)
    if u_start > 0.0:
        u = u_start
    elif rm1 < 1.0:
        u = math.sqrt(6.0 * rm1)  # sinh(u)/u ~ 1 + u^2/6
    else:
        u = target + math.log(2.0 * max(1.0, target))  # sinh(u)/u ~ e^u / (2u)
        u = target + math.log(2.0 * u)
    # Newton with _log_sinhc and langevin inlined (the same operations, in the same order)
    log, log1p, exp, tanh, isinf = math.log, math.log1p, math.exp, math.tanh, math.isinf
    for _ in range(NEWTON_ITERATIONS):
        if u < SERIES_U:
            u2 = u * u
            s = u2 / 6.0 * (1.0 + u2 / 20.0 * (1.0 + u2 / 42.0 * (1.0 + u2 / 72.0
                                                                   * (1.0 + u2 / 110))))
            f = log1p(s)
            slope = u / 3.0 * (1.0 - u2 / 15.0 * (1.0 - 2.0 * u2 / 21.0 * (1.0 - u2 / 10.0)))
        else:
            f = u + log1p(-exp(-2.0 * u)) - log(2.0 * u)
            slope = 1.0 if isinf(u) else 1.0 / tanh(u) - 1.0 / u
        step = (f - target) / slope
        u_new = u - step
        if u_new <= 0.0:
            u_new = 0.5 * u
        if abs(u_new - u) <= NEWTON_TOL * u:
            return u_new
        u = u_new
    return u


def catenary_end_force(dx: float, dy: float, length: float, weight: float,
                       u_start: float = 0.0) -> tuple[float, float, float]:
    """Force of a hanging cable on its free end, and the catenary parameter used.

    The cable of ``length`` [m] and weight per length ``weight`` [N/m] (gravity along -y) hangs
    from a fixed point to the end at ``(dx, dy)`` [m] relative to it. In the frame with x along the
    span (from the fixed point towards the end) and y up, the catenary is
    ``y = a cosh((x - x0)/a) + C``; the end at ``x2`` feels
    ``-weight * a * (1, sinh((x2 - x0)/a))``.
    With ``u = h/(2a)`` and ``v/length = tanh((m - x0)/a)`` (m the mid-span) this is, exactly,

    * a pull along the chord towards the fixed point of ``weight * d / (2u)`` (d the chord), plus
    * a downward pull ``weight * (length + v * L(u)) / 2`` with ``L(u) = coth(u) - 1/u``.

    Its limits are finite: ``h -> 0`` (U-loop, u -> inf) gives ``(0, -weight (length + v)/2)``, the
    weight of the strand hanging below the end; near taut (u -> 0) the chord tension diverges, so
    chords beyond ``(1 - TAUT_SLACK) length`` are evaluated at that chord (see ``TAUT_SLACK``).

    Returns:
        ``(fx, fy, u)``: the force on the end [N] and the catenary parameter [-] (``inf`` for the
        U-loop, 0 for a zero weight).
    """
    d = math.hypot(dx, dy)
    if weight <= 0.0:
        return 0.0, 0.0, 0.0
    if d <= SPAN_EPS:
        return 0.0, -0.5 * weight * length, math.inf
    d_max = (1.0 - TAUT_SLACK) * length
    scale = d_max / d if d > d_max else 1.0
    h = abs(dx) * scale
    v = dy * scale
    if h <= SPAN_EPS:
        return 0.0, -0.5 * weight * (length + v), math.inf
    u = catenary_parameter(h, v, length, u_start)
    t_chord = weight * d * scale / (2.0 * u)  # chord tension [N]
    w_end = 0.5 * weight * (length + v * langevin(u))  # downward share [N]
    return -t_chord * dx / d, -t_chord * dy / d - w_end, u


class LumpedTether(TetherBase):
    """The cable as one force on the robot at its attachment point, every physics step.

    Notation: ``lambda`` = ``mass_per_length`` [kg/m], ``l`` the cable length [m], ``A`` the
    anchor, ``P`` the attachment point, ``d = |P - A|``, ``g_in = g sin(alpha)``,
    ``g_n = g cos(alpha)``. The pull is the sum of

    1. **Weight.** In-plane: the cable hangs in the panel plane as a catenary from ``A`` to ``P``
       under ``lambda g_in`` (see :func:`catenary_end_force`); the robot carries its end force:
       along the chord ``lambda g_in d / (2u)`` towards the anchor, plus
       ``lambda g_in (l + v L(u))/2`` down-slope. Directly below the anchor this is the weight of
       the strand below the robot, ``lambda g_in (l - |v|)/2``. Normal: on a surface facing down
       (``g_n < 0``) a length ``ceiling_sag`` hangs off the robot and pulls it off the surface
       with ``lambda |g_n| ceiling_sag`` (``normal_pull``, which reduces the normal force).
    2. **Drag** of the cable lying on the surface (``g_n > 0``): Coulomb friction
       ``F_d = friction * lambda g_n * l_drag`` opposing the attachment point's velocity ``v_P``,
       regularised as ``-F_d v_P / (|v_P| + drag_speed)``. ``l_drag = DRAG_LENGTH_FRACTION * l``
       (the whole cable lies on the panel): by power balance, ``F v = sum(mu lambda g_n |v_i| ds)``,
       and the cable's points move on average at half the robot's speed (from 0 at the anchor to
       ``v`` at the robot). The smooth law is acceptable because this force is dissipative only
       (``F . v_P <= 0``): it never has to *hold* the robot; the wheels' true Coulomb friction does
       that. Below ``drag_speed`` it is weaker than Coulomb.
    3. **Length limit**: once ``d > l`` a stiff damped spring, ``-(k ext + c d'(t)) u`` with
       ``ext = d - l``, ``u = (P - A)/d``; its tension is clamped at 0 (never pushes).

    Assumptions and limits: the cable is inextensible below ``l`` and lies in the panel plane
    (straight line of sight to the anchor: obstacles are ignored, use the chain model for draping);
    the catenary is the frictionless static shape (on an incline, friction of the lying cable could
    hold other shapes; the drag term acts only with motion); the cable's own inertia and its
    dynamics (swing, waves) are ignored; near taut the sag tension is held at its value at a slack
    of ``TAUT_SLACK * l``; the attachment height is neglected. The catenary is re-solved only
    after the attachment point moved ``CATENARY_CACHE_DISTANCE``.
    """

    name = "lumped"

    def __init__(self, cfg: TetherConfig, *, anchor: tuple[float, float], length: float) -> None:
        super().__init__()
        self.cfg = cfg
        self.anchor = (float(anchor[0]), float(anchor[1]))  # [m]
        self.length = float(length)  # [m]
        self._weight_in = 0.0  # in-plane cable weight per length [N/m]
        self._drag = 0.0  # Coulomb level of the drag [N]
        self._cache_point = (math.inf, math.inf)  # where the catenary force was solved [m]
        self._cache_force = (0.0, 0.0)  # its in-plane force on the robot [N]
        self._u = 0.0  # last catenary parameter (warm start) [-]
        self._attach = (float(cfg.attach_x), 0.0)  # attachment point, body frame [m]
        self.weight_pull = (0.0, 0.0)  # catenary (weight) part of the pull [N]
        self.drag_pull = (0.0, 0.0)  # drag part of the pull [N]
        self.spring_pull = (0.0, 0.0)  # length-limit part of the pull [N]

    def reset(self, world: World) -> None:
        """Take the surface's gravity split; compute the first force at the robot's pose."""
        super().reset(world)
        cfg = self.cfg
        surface = world.surface
        lam = cfg.mass_per_length
        # sin(pi) is 1.2e-16, not 0: a ceiling, like a floor, has no in-plane cable weight (the
        # catenary of a 1e-17 N/m cable is a force of ~1e-16 N, not worth a Newton solve per step)
        self._weight_in = (lam * surface.g_inplane if surface.g_inplane > G_NORMAL_EPS else 0.0)
        g_n = surface.g_normal
        self._drag = (cfg.friction * lam * g_n * DRAG_LENGTH_FRACTION * self.length
                      if g_n > G_NORMAL_EPS else 0.0)
        self.normal_pull = ceiling_normal_pull(cfg, g_n)
        self._cache_point = (math.inf, math.inf)
        self._u = 0.0
        self.update(world, world.cfg.sim.physics_dt)

    def update(self, world: World, dt: float) -> None:
        """Compute ``pull``, ``point`` and ``extension`` for the robot's current state.

        ``dt`` (the physics step [s]) is unused: the force follows from the pose and velocity.
        """
        robot = world.robot
        px, py = robot.local_to_world(self._attach)
        self.point = (px, py)
        ax, ay = self.anchor
        dx = px - ax
        dy = py - ay
        fx = fy = 0.0
        # 1. weight share (catenary), re-solved once the point has moved
        if self._weight_in > 0.0:
            cx, cy = self._cache_point
            if abs(px - cx) + abs(py - cy) > CATENARY_CACHE_DISTANCE:
                u0 = self._u
                wx, wy, u = catenary_end_force(dx, dy, self.length, self._weight_in,
                                               u0 if 0.0 < u0 < math.inf else 0.0)
                self._u = u
                self._cache_point = (px, py)
                self._cache_force = (wx, wy)
            fx, fy = self._cache_force
            self.weight_pull = (fx, fy)
        else:
            self.weight_pull = _ZERO
        d = math.hypot(dx, dy)
        ext = d - self.length
        drag = self._drag
        if drag > 0.0 or ext > 0.0:  # the attachment point's velocity is needed
            vx, vy = robot.velocity_at_world_point((px, py))
            # 2. drag of the lying cable, opposing the attachment point's velocity
            if drag > 0.0:
                cfg = self.cfg
                k = drag / (math.hypot(vx, vy) + cfg.drag_speed)
                self.drag_pull = (-k * vx, -k * vy)
                fx -= k * vx
                fy -= k * vy
        # 3. length limit: stiff damped spring, pulls only
        if ext > 0.0:
            cfg = self.cfg
            self.spring_pull = _ZERO
            ux, uy = dx / d, dy / d
            tension = cfg.stiffness * ext + cfg.damping * (ux * vx + uy * vy)
            if tension > 0.0:
                self.spring_pull = (-tension * ux, -tension * uy)
                fx -= tension * ux
                fy -= tension * uy
            self.extension = ext
        else:
            self.spring_pull = _ZERO
            self.extension = 0.0
        self.pull = (fx, fy)
