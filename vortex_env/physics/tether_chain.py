"""The chain tether model (SPEC §4): the cable as a chain of rigid links in the pymunk space.

The higher-fidelity option: the cable's weight, inertia, drag and draping around obstacles come out
of the solver. About 2-3 times the cost of the lumped model per World.step (~100-150 us vs ~55).

Known limitation: a chain hanging as a straight vertical U-loop below its anchor on a wall does
not settle (the straight strands sit at the slide joints' limits, which then share the fold's
load, and the wall gives no damping): the robot's averaged pull is ~0.33 N against the static
0.294 N of the strand it carries (+11 %; ``tests/physics/test_tether.py``, an expected failure).
Off that degenerate case the chain agrees with the hand catenary to ~0.01 %.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import pymunk

from vortex_env.config import TetherConfig
from vortex_env.physics.chipmunk import body_handle, cp
from vortex_env.physics.tether_base import G_NORMAL_EPS, TetherBase, ceiling_normal_pull
from vortex_env.physics.tether_lumped import TAUT_SLACK

if TYPE_CHECKING:  # type hints only: avoids an import cycle with world.py
    from vortex_env.physics.world import World

#: pymunk shape-filter group of the chain links and the robot: shapes of one non-zero group never
#: collide with each other, so the links pass through each other and the robot, not obstacles [-]
TETHER_GROUP = 0x7E7E

#: discrete catenary layout: range of the normalised horizontal tension H / w_link searched [-],
#: and bisection iterations (outer, on ln(H / w); inner, on the vertical tension) [-]
LAYOUT_TENSION_RANGE = (1e-9, 1e9)
LAYOUT_ITERATIONS = 80
#: their relative tolerance [-]
LAYOUT_TOL = 1e-12


def _layout_sums(eta: float, c: float, n: int) -> tuple[float, float]:
    """Sums of the link direction components ``(x, y)`` for tension ``(eta, c + j)``, j < n."""
    sx = sy = 0.0
    for j in range(n):
        vj = c + j
        r = math.hypot(eta, vj)
        if r > 0.0:
            sx += eta / r
            sy += vj / r
    return sx, sy


def _layout_vertical(eta: float, target: float, n: int) -> float:
    """The normalised vertical tension ``c`` whose links reach the height ``target * seg``.

    ``sum_j (c + j) / hypot(eta, c + j)`` increases with ``c``; every term lies between
    ``c / hypot(eta, c)`` and ``(c + n - 1) / hypot(eta, c + n - 1)``, which brackets the root in
    ``[c_hi - (n - 1), c_hi]`` with ``c_hi = eta t / sqrt(1 - t^2)``, ``t = target / n``.
    """
    t = target / n
    c_hi = eta * t / math.sqrt(1.0 - t * t)  # |t| < 1: the chord is shorter than the cable
    lo, hi = c_hi - (n - 1), c_hi
    for _ in range(LAYOUT_ITERATIONS):
        mid = 0.5 * (lo + hi)
        if _layout_sums(eta, mid, n)[1] < target:
            lo = mid
        else:
            hi = mid
        if hi - lo <= LAYOUT_TOL * (1.0 + abs(mid)):
            break
    return 0.5 * (lo + hi)


def chain_layout(dx: float, dy: float, n: int, seg: float) -> list[tuple[float, float]]:
    """Node positions of ``n`` links of length ``seg`` hanging from (0, 0) to ``(dx, dy)`` [m].

    The static shape of the discrete chain under gravity along -y (the discrete catenary): every
    link carries the same horizontal tension ``H`` and the vertical tension grows by one link weight
    ``w`` per node, so link ``j`` points along ``(H, V0 + j w)``. ``H / w`` and ``V0 / w`` are found
    by nested bisection so that the links end at ``(dx, dy)``. Where no exact solution exists (the
    degenerate vertical U-loop, or a chord beyond ``(1 - TAUT_SLACK)`` of the length: then the
    links lie straight along the chord) the remaining end error is spread evenly over the links, so
    that no joint starts stretched by more than ``|error| / n``. Returns ``n + 1`` points, the first
    ``(0, 0)`` and the last ``(dx, dy)``.
    """
    length = n * seg
    d = math.hypot(dx, dy)
    sign = 1.0 if dx >= 0.0 else -1.0
    if d >= (1.0 - TAUT_SLACK) * length:
        dirs = [(dx / d, dy / d)] * n
    else:
        tx, ty = abs(dx) / seg, dy / seg
        lo, hi = (math.log(x) for x in LAYOUT_TENSION_RANGE)
        for _ in range(LAYOUT_ITERATIONS):
            mid = 0.5 * (lo + hi)
            eta = math.exp(mid)
            c = _layout_vertical(eta, ty, n)
            if _layout_sums(eta, c, n)[0] < tx:
                lo = mid
            else:
                hi = mid
            if hi - lo <= LAYOUT_TOL:
                break
        eta = math.exp(0.5 * (lo + hi))
        c = _layout_vertical(eta, ty, n)
        dirs = []
        for j in range(n):
            r = math.hypot(eta, c + j)
            dirs.append((sign * eta / r, (c + j) / r) if r > 0.0 else (0.0, -1.0))
    pts = [(0.0, 0.0)]
    x = y = 0.0
    for ex, ey in dirs:
        x += seg * ex
        y += seg * ey
        pts.append((x, y))
    rx, ry = dx - x, dy - y
    return [(px + rx * j / n, py + ry * j / n) for j, (px, py) in enumerate(pts)]


class ChainTether(TetherBase):
    """The cable as ``chain_links`` rigid links (pymunk bodies) joined by pivot joints.

    * Links: ``n = chain_links`` rods of length ``l / n`` and mass ``lambda l / n`` (uniform rods,
      moment ``m s^2 / 12``), each with a segment shape of radius ``chain_radius`` that collides
      with obstacles but, through the shape-filter group ``TETHER_GROUP`` (also given to the robot's
      shape), not with the other links or the robot: the cable drapes around obstacles.
    * Joints: a pivot from the static body at the anchor to the first link, pivots between links,
      and a pivot from the last link to the robot chassis at ``(attach_x, 0)``.
    * Length limit: a chain of ~24 light links (grams) between a static anchor and a 2.2 kg robot
      does not converge in 10 solver iterations (the robot's 13 N traction tore it open by 0.2 m),
      so, as "long-range attachments" of position-based rope models, unilateral slide joints
      (``max`` only) keep the far end of each link within its arc length ``(j + 1) s`` of the
      anchor, the robot's attachment point within ``l`` of it, and the start of each link within
      ``(n - j) s`` of the robot. They never act on a slack cable (a chord is never longer than the
      arc) and make the taut cable inextensible in one iteration along straight runs; draped around
      an obstacle the run across the contact is only as stiff as the solver makes it (~1-2 cm under
      13 N). The length limit is rigid here: ``stiffness`` and ``damping`` are the lumped model's.
      ``extension`` is the stretch of the joint path beyond ``l`` (solver residual), computed when
      read. The cable's pull reaches the robot through these joints: ``applies_force = False``.
    * Gravity's in-plane part acts on the links through the space's gravity.
    * Surface friction (``g cos(alpha) > 0``): per link a velocity-only pivot (``max_bias = 0``) to
      the static body with ``max_force = friction m_link g cos(alpha)``, and a velocity-only gear
      joint with the Coulomb torque of a rod spinning about its centre,
      ``friction m_link g cos(alpha) s / 4`` (pymunk's ``examples/tank.py`` friction). None on a
      wall or a downward-facing surface (the cable does not press on it).
    * ``normal_pull`` on a downward-facing surface as in the lumped model (``ceiling_sag``).
    * Reset lays the links out as the discrete catenary from the anchor to the attachment point
      (:func:`chain_layout`): the static shape on an inclined panel, a sensible slack shape
      elsewhere; the links start at rest, joints closed.

    ``pull`` is the force of the robot's joints to the chain, from their impulses of the last
    physics step (pymunk gives only magnitudes ``|J|``; ``force = |J| / dt``). The slide joints act
    along their own lines. For the last pivot: in static equilibrium a uniform pinned rod passes on
    its axial tension plus half its weight, so its pull is ``-T e - (0, w/2)`` with ``e`` the last
    link's axis (towards the robot), ``w = m_link g sin(alpha)``, and ``T >= 0`` chosen so that its
    magnitude is ``|J| / dt``. The error of this reconstruction is of the order of one link's weight
    or friction while the last link accelerates.

    Limits: one physics step of lag in the reported ``pull``; links are rigid (no bending
    stiffness, no elasticity); undamped on a wall (no friction, no air drag: a disturbed chain
    swings on); no cable-on-cable contact; the cable's twist is only counted, not modelled.
    """

    name = "chain"
    applies_force = False

    def __init__(self, cfg: TetherConfig, *, anchor: tuple[float, float], length: float) -> None:
        super().__init__()
        self.cfg = cfg
        self.anchor = (float(anchor[0]), float(anchor[1]))  # [m]
        self.length = float(length)  # [m]
        self.n = int(cfg.chain_links)
        self.seg = self.length / self.n  # link length [m]
        self.link_mass = cfg.mass_per_length * self.seg  # [kg]
        self.links: list[pymunk.Body] = []
        self.joints: list[pymunk.PivotJoint] = []  # anchor, between links, robot
        self.friction_joints: list[pymunk.Constraint] = []
        self.limits: list[pymunk.SlideJoint] = []  # long-range attachments, the robot's last
        self.back_limits: list[pymunk.SlideJoint] = []  # long-range attachments to the robot
        self._objects: list = []
        self._space: pymunk.Space | None = None
        self._half_weight = 0.0  # half a link's in-plane weight [N]

    # ------------------------------------------------------------------ lifecycle
    def reset(self, world: World) -> None:
        """(Re)build the chain in ``world.space``, laid out from the anchor to the robot at rest."""
        super().reset(world)
        cfg = self.cfg
        body = world.robot.body
        px, py = body.local_to_world((cfg.attach_x, 0.0))
        self.point = (px, py)
        ax, ay = self.anchor
        nodes = chain_layout(px - ax, py - ay, self.n, self.seg)
        self._build(world, [(ax + x, ay + y) for x, y in nodes])
        self._half_weight = 0.5 * self.link_mass * max(0.0, world.surface.g_inplane)
        self.normal_pull = ceiling_normal_pull(cfg, world.surface.g_normal)
        shape = world.robot.shape
        f = shape.filter
        shape.filter = pymunk.ShapeFilter(group=TETHER_GROUP, categories=f.categories, mask=f.mask)

    def _build(self, world: World, nodes: list[tuple[float, float]]) -> None:
        """Fresh bodies, shapes and joints (no stale warm-start impulses after a reset)."""
        space = world.space
        if self._space is space and self._objects:
            space.remove(*self._objects)
        cfg, seg, m = self.cfg, self.seg, self.link_mass
        half = 0.5 * seg
        static = space.static_body
        links, shapes = [], []
        for (x0, y0), (x1, y1) in zip(nodes[:-1], nodes[1:], strict=True):
            link = pymunk.Body(m, m * seg * seg / 12.0)
            link.position = (0.5 * (x0 + x1), 0.5 * (y0 + y1))
            link.angle = math.atan2(y1 - y0, x1 - x0)
            shape = pymunk.Segment(link, (-half, 0.0), (half, 0.0), cfg.chain_radius)
            shape.filter = pymunk.ShapeFilter(group=TETHER_GROUP)
            shape.friction = 0.0
            shape.elasticity = 0.0
            links.append(link)
            shapes.append(shape)
        joints = [pymunk.PivotJoint(static, links[0], self.anchor, (-half, 0.0))]
        for a, b in zip(links[:-1], links[1:], strict=True):
            joints.append(pymunk.PivotJoint(a, b, (half, 0.0), (-half, 0.0)))
        joints.append(pymunk.PivotJoint(links[-1], world.robot.body, (half, 0.0),
                                        (cfg.attach_x, 0.0)))
        # long-range attachments: the far end of link j never gets farther than its arc length
        # (j + 1) s from the anchor, and the robot's attachment point not farther than l
        limits = [pymunk.SlideJoint(static, link, self.anchor, (half, 0.0), 0.0, (j + 1) * seg)
                  for j, link in enumerate(links[:-1]) if j > 0]
        limits.append(pymunk.SlideJoint(static, world.robot.body, self.anchor,
                                        (cfg.attach_x, 0.0), 0.0, self.length))
        # and from the robot: the start of link j not farther than (n - j) s from the robot
        n = len(links)
        back = [pymunk.SlideJoint(world.robot.body, link, (cfg.attach_x, 0.0), (-half, 0.0), 0.0,
                                  (n - j) * seg)
                for j, link in enumerate(links) if 0 < j < n - 1]
        friction: list[pymunk.Constraint] = []
        g_n = world.surface.g_normal
        if g_n > G_NORMAL_EPS and cfg.friction > 0.0:
            f_max = cfg.friction * m * g_n  # Coulomb force of one link [N]
            for link in links:
                slide = pymunk.PivotJoint(static, link, (0.0, 0.0), (0.0, 0.0))
                slide.max_bias = 0.0
                slide.max_force = f_max
                spin = pymunk.GearJoint(static, link, 0.0, 1.0)
                spin.max_bias = 0.0
                spin.max_force = f_max * seg / 4.0  # Coulomb torque of a rod about its centre
                friction += [slide, spin]
        self.links, self.joints, self.friction_joints = links, joints, friction
        self.limits = limits
        self.back_limits = back
        self._objects = [*links, *shapes, *joints, *limits, *back, *friction]
        space.add(*self._objects)
        self._space = space

    # ------------------------------------------------------------------ physics step
    def update(self, world: World, dt: float) -> None:
        """Read the force of the robot's joints to the chain (previous physics step, ``dt`` [s])."""
        if not self.links:  # not reset into this world yet
            return
        body = world.robot.body
        px, py = body.local_to_world((self.cfg.attach_x, 0.0))
        self.point = (px, py)
        f = self.joints[-1].impulse / dt  # [N]
        last = self.links[-1]
        ex, ey = math.cos(last.angle), math.sin(last.angle)
        w2 = self._half_weight
        # |-T e - (0, w/2)| = f  ->  T^2 + w ey T + w^2/4 - f^2 = 0
        disc = f * f - w2 * w2 * ex * ex
        tension = max(0.0, -w2 * ey + math.sqrt(disc)) if disc > 0.0 else 0.0
        fx, fy = -tension * ex, -tension * ey - w2
        # the length limit's rope from the anchor pulls along the chord
        j = self.limits[-1].impulse
        if j > 0.0:
            dx, dy = px - self.anchor[0], py - self.anchor[1]
            d = math.hypot(dx, dy)
            if d > 0.0:
                fx -= j / dt * dx / d
                fy -= j / dt * dy / d
        for k, lim in enumerate(self.back_limits):
            j = lim.impulse
            if j > 0.0:
                qx, qy = self.links[k + 1].local_to_world((-0.5 * self.seg, 0.0))
                dx, dy = qx - px, qy - py
                d = math.hypot(dx, dy)
                if d > 0.0:
                    fx += j / dt * dx / d
                    fy += j / dt * dy / d
        self.pull = (fx, fy)

    # ------------------------------------------------------------------ readings
    def nodes(self) -> list[tuple[float, float]]:
        """The joint path [m]: anchor, midpoints of the joined link ends, attachment point."""
        half = 0.5 * self.seg
        ahead, behind = (half, 0.0), (-half, 0.0)
        to_world = cp.cpBodyLocalToWorld  # what Body.local_to_world calls, without the Vec2d
        pts = [self.anchor]
        for a, b in zip(self.links[:-1], self.links[1:], strict=True):
            pa = to_world(body_handle(a), ahead)
            pb = to_world(body_handle(b), behind)
            pts.append((0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y)))
        pts.append(self.point)
        return pts

    @property
    def extension(self) -> float:
        """Stretch of the joint path beyond the cable length [m], >= 0."""
        if not self.links:
            return 0.0
        pts = self.nodes()
        path = 0.0  # added left to right (not sum(): Python 3.12's is compensated)
        for p, q in zip(pts[:-1], pts[1:], strict=True):
            path += math.dist(p, q)
        return max(0.0, path - self.length)

    @extension.setter
    def extension(self, value: float) -> None:
        """Computed from the links; the base class's reset writes 0 here, which is ignored."""
