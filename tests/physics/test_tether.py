"""Tether models against hand-computed numbers (SPEC §4). No gymnasium: Worlds built directly."""

import math

import pytest

from vortex_env.config import G, PhysicsConfig
from vortex_env.physics.adhesion import critical_force
from vortex_env.physics.surface import Surface
from vortex_env.physics.tether import NoTether, make_tether
from vortex_env.physics.tether_chain import ChainTether, chain_layout
from vortex_env.physics.tether_lumped import LumpedTether, catenary_end_force
from vortex_env.physics.world import World

CFG = PhysicsConfig()
R, TC = CFG.robot, CFG.tether
DT = CFG.sim.control_dt
LAM_G = TC.mass_per_length * G  # cable weight per length: 0.06 * 9.81 = 0.5886 N/m


def make_world(kind, inclination_deg, *, anchor, length, position, yaw, force=0.0, obstacles=()):
    tether = make_tether(kind, TC, anchor=anchor, length=length)
    w = World(CFG, Surface.from_degrees(inclination_deg), tether=tether, obstacles=obstacles)
    throttle = w.edf.throttle_for(force)
    w.reset(position, yaw, throttle)
    return w, tether, throttle


def wall_hanging(kind, attach, length=2.0):
    """Robot facing down on a wall, held at 1.2 F_c, its rear attachment point at ``attach``."""
    fc = critical_force(R.mass, R.mu_static, math.pi / 2)  # m g / mu_s = 36.1 N
    # yaw -pi/2: body x points down, the rear point (attach_x < 0) lies above the centre
    centre = (attach[0], attach[1] + TC.attach_x)
    return make_world(kind, 90, anchor=(0.0, 0.0), length=length, position=centre,
                      yaw=-math.pi / 2, force=1.2 * fc)


def settled_pull(w, tether, throttle, settle=1.0, average=1.0):
    for _ in range(int(settle / DT)):
        w.step(0.0, 0.0, throttle)
    fx = fy = 0.0
    n = int(average / DT)
    for _ in range(n):
        w.step(0.0, 0.0, throttle)
        fx += tether.pull[0] / n
        fy += tether.pull[1] / n
    return fx, fy


# ---------------------------------------------------------------------- factory and interface
def test_make_tether_makes_each_kind():
    assert isinstance(make_tether("none", TC, anchor=(0, 0), length=1.0), NoTether)
    assert isinstance(make_tether("lumped", TC, anchor=(0, 0), length=1.0), LumpedTether)
    chain = make_tether("chain", TC, anchor=(0, 0), length=1.0)
    assert isinstance(chain, ChainTether) and chain.applies_force is False


def test_make_tether_names_the_kinds_for_a_bad_kind():
    with pytest.raises(ValueError, match="tether.*none.*lumped.*chain"):
        make_tether("rope", TC, anchor=(0, 0), length=1.0)


def test_make_tether_refuses_a_zero_length():
    with pytest.raises(ValueError, match="length"):
        make_tether("lumped", TC, anchor=(0, 0), length=0.0)


def _lumped_on_the_floor():
    """``(world, tether)``: a 3 m lumped cable from the origin to a floor robot at (0.5, 0.2),
    yaw 0.3."""
    w, tether, _ = make_world("lumped", 0, anchor=(0.0, 0.0), length=3.0, position=(0.5, 0.2),
                              yaw=0.3)
    return w, tether


def test_point_is_the_rear_attachment():
    _, tether = _lumped_on_the_floor()
    # rear point: centre + attach_x (cos yaw, sin yaw) = (0.5 - 0.1 cos 0.3, 0.2 - 0.1 sin 0.3)
    assert tether.point == pytest.approx((0.5 - 0.1 * math.cos(0.3), 0.2 - 0.1 * math.sin(0.3)))


def test_twist_counts_net_yaw():
    w, tether = _lumped_on_the_floor()
    for _ in range(int(2.0 / DT)):
        w.step(-1.0, 1.0, 0.0)  # spin in place, counter-clockwise
    assert tether.twist == pytest.approx(w.robot.yaw - 0.3, abs=1e-12)
    assert tether.twist > 1.0


def test_catenary_force_is_finite_everywhere():
    # taut, beyond the length, vertical U-loop, tiny span, at the anchor, above the anchor
    for dx, dy in [(2.5, 0.0), (1.999999, 0.0), (0.0, -1.0), (1e-12, -1.0), (0.0, 0.0),
                   (0.0, 1.5), (-1.0, 1.7), (1.0, -1.7320), (1e-7, 1.9999999)]:
        fx, fy, _ = catenary_end_force(dx, dy, 2.0, LAM_G)
        assert math.isfinite(fx) and math.isfinite(fy)
        assert math.hypot(fx, fy) < 100.0  # [N]; the sag tension is capped near taut
    # U-loop limit: robot directly below (v = -d) or above (v = +d) the anchor carries the strand
    # hanging below it, lambda g (l + v) / 2: (2 - 1)/2 and (2 + 1.5)/2 metres of cable
    assert catenary_end_force(0.0, -1.0, 2.0, LAM_G)[1] == pytest.approx(-LAM_G * 0.5)
    assert catenary_end_force(0.0, 1.5, 2.0, LAM_G)[1] == pytest.approx(-LAM_G * 1.75)
    # near-continuity with a span of a micrometre
    assert catenary_end_force(1e-6, -1.0, 2.0, LAM_G)[1] == pytest.approx(-LAM_G * 0.5, rel=1e-4)


def test_chain_layout_closes_every_joint():
    seg = 2.0 / 24
    for dx, dy in [(1.0, -0.5), (-0.7, 0.3), (1.9, 0.1), (0.0, -1.0)]:
        pts = chain_layout(dx, dy, 24, seg)
        assert pts[0] == (0.0, 0.0) and pts[-1] == pytest.approx((dx, dy), abs=1e-12)
        for p, q in zip(pts[:-1], pts[1:], strict=True):
            assert math.dist(p, q) == pytest.approx(seg, rel=1e-9)


# ---------------------------------------------------------------------- length limit
def test_lumped_floor_length_limit_is_a_stiff_spring():
    # floor, zero adhesion: N = m g = 21.68 N, traction at most mu_s N = 13.0 N (sliding 10.84 N)
    length = 1.0
    w, tether, _ = make_world("lumped", 0, anchor=(0.0, 0.0), length=length, position=(0.8, 0.0),
                              yaw=0.0)  # attachment at x = 0.7, facing away from the anchor
    max_ext = 0.0
    for _ in range(int(3.0 / DT)):
        w.step(1.0, 1.0, 0.0)
        max_ext = max(max_ext, tether.extension)
    n = R.mass * G
    ext = tether.extension
    assert abs(w.robot.body.velocity.x) < 1e-4  # stalled, wheels slipping: quasi-steady
    # restoring force = k ext (damping and drag vanish at rest); here it is the sliding traction
    assert tether.magnitude == pytest.approx(TC.stiffness * ext, rel=0.05)
    assert ext == pytest.approx(R.mu_kinetic * n / TC.stiffness, rel=0.05)  # 10.84/5000 = 2.2 mm
    # it cannot go more than a few mm beyond: the static stretch at mu_s N (2.6 mm) plus the
    # arrest of the robot's kinetic energy at full speed, v sqrt(m / k) = 0.18 sqrt(2.21/5000)
    # = 3.8 mm, bounds it
    bound = R.mu_static * n / TC.stiffness + R.max_wheel_speed * math.sqrt(R.mass / TC.stiffness)
    assert max_ext < bound  # 6.4 mm
    assert max_ext < 0.005


def test_chain_floor_length_limit_holds_the_robot():
    length = 1.0
    w, tether, _ = make_world("chain", 0, anchor=(0.0, 0.0), length=length, position=(0.8, 0.0),
                              yaw=0.0)
    for _ in range(int(3.0 / DT)):
        w.step(1.0, 1.0, 0.0)
    chord = math.dist(tether.point, (0.0, 0.0))
    assert chord - length < 1e-3
    assert tether.extension < 2e-3
    # stalled against the inextensible cable: the pull balances the sliding traction mu_k m g
    assert tether.magnitude == pytest.approx(R.mu_kinetic * R.mass * G, rel=0.05)  # 10.84 N


# ---------------------------------------------------------------------- weight on a wall
def test_lumped_wall_directly_below_anchor_carries_its_strand():
    d, length = 1.0, 2.0
    w, tether, thr = wall_hanging("lumped", (0.0, -d), length)
    fx, fy = settled_pull(w, tether, thr)
    assert math.hypot(*w.robot.position) == pytest.approx(d - TC.attach_x, abs=1e-3)  # held
    # U-loop: the robot carries the strand below it, lambda g (l - d) / 2 = 0.5886 * 0.5 = 0.294 N
    assert fy == pytest.approx(-LAM_G * (length - d) / 2, rel=1e-3)
    assert abs(fx) < 1e-4


# hand catenary for anchor (0, 0), end (h, v) = (1, -0.5), l = 2 (solved offline, mpmath):
# l = a [sinh((h - x0)/a) + sinh(x0/a)],  v = a [cosh((h - x0)/a) - cosh(x0/a)]
CAT_A, CAT_X0 = 0.23585832, 0.56024124  # [m]


def test_hand_catenary_numbers_satisfy_the_catenary():
    h, v, length = 1.0, -0.5, 2.0
    a, x0 = CAT_A, CAT_X0
    assert a * (math.sinh((h - x0) / a) + math.sinh(x0 / a)) == pytest.approx(length, abs=1e-6)
    assert a * (math.cosh((h - x0) / a) - math.cosh(x0 / a)) == pytest.approx(v, abs=1e-6)


def test_lumped_wall_offset_matches_hand_catenary():
    w, tether, thr = wall_hanging("lumped", (1.0, -0.5), 2.0)
    fx, fy = settled_pull(w, tether, thr)
    # robot end force -lambda g a (1, sinh((h - x0)/a)) = (-0.1388, -0.4371) N
    a, x0 = CAT_A, CAT_X0
    assert fx == pytest.approx(-LAM_G * a, rel=1e-3)
    assert fy == pytest.approx(-LAM_G * a * math.sinh((1.0 - x0) / a), rel=1e-3)


@pytest.mark.parametrize("attach", [(0.0, -1.0), (1.0, -0.5)])
def test_chain_wall_pull_agrees_with_lumped(attach):
    wl, tl, thr = wall_hanging("lumped", attach)
    lumped = settled_pull(wl, tl, thr)
    wc, tc, thr = wall_hanging("chain", attach)
    chain = settled_pull(wc, tc, thr)
    # a loose cross-check of the two models; the hand numbers are the two tests below
    # (measured: (0, -0.328) vs (0, -0.294); (-0.1388, -0.4372) vs (-0.1388, -0.4371))
    assert math.dist(chain, lumped) < 0.2 * math.hypot(*lumped)
    assert chain[1] == pytest.approx(lumped[1], rel=0.2)


def test_chain_wall_offset_matches_hand_catenary():
    # the same hanging cable as test_lumped_wall_offset_matches_hand_catenary, as 24 rigid links:
    # robot end force -lambda g a (1, sinh((h - x0)/a)) = (-0.1388, -0.4371) N for the end
    # (h, v) = (1, -0.5) below an anchor (0, 0), l = 2 (CAT_A, CAT_X0 above). The static
    # discrete catenary of 24 links (equal horizontal tension H, vertical tension one link weight
    # more per node) ends within 0.03 % of that; 2 % leaves room for the settling chain and the
    # reconstruction of the last link's half weight (w/2 = 0.025 N) in the reported pull
    w, tether, thr = wall_hanging("chain", (1.0, -0.5), 2.0)
    assert tether.n == 24
    fx, fy = settled_pull(w, tether, thr)
    a, x0 = CAT_A, CAT_X0
    assert fx == pytest.approx(-LAM_G * a, rel=0.02)  # -0.1388 N
    assert fy == pytest.approx(-LAM_G * a * math.sinh((1.0 - x0) / a), rel=0.02)  # -0.4371 N


@pytest.mark.xfail(strict=True, reason=(
    "chain U-loop straight below the anchor on a wall: the robot's averaged pull is ~0.33 N, "
    "11 % above the static 6 links' weight 0.294 N. The vertical U is statically indeterminate "
    "with the long-range-attachment slide joints (straight strands sit exactly at their "
    "limits, so they share the fold's load with the links), and on a wall the chain has no "
    "damping, so it swings instead of settling (0.30 N with those joints slackened)"))
def test_chain_wall_directly_below_anchor_carries_its_strand():
    # chord d = 1 m of an l = 2 m chain of 24 links (s = 1/12 m): a vertical U-loop with k links
    # down from the anchor and 24 - k up to the robot, k s - (24 - k) s = d -> k = 18. The fold
    # node is weightless, and two vertical links can only pull it up, so both pull zero: the
    # robot carries its 6 links, 6 * lambda g s = lambda g (l - d)/2 = 0.5886 * 0.5 = 0.294 N,
    # the continuous U-loop's number
    w, tether, thr = wall_hanging("chain", (0.0, -1.0), 2.0)
    fx, fy = settled_pull(w, tether, thr)
    assert abs(fx) < 0.02 * LAM_G * 0.5
    assert fy == pytest.approx(-LAM_G * (2.0 - 1.0) / 2, rel=0.02)


# ---------------------------------------------------------------------- ceiling and drag
@pytest.mark.parametrize("kind", ["lumped", "chain"])
def test_ceiling_normal_pull_is_the_hanging_sag(kind):
    f = 1.66 * R.mass * G  # F_ref on the ceiling
    w, tether, thr = make_world(kind, 180, anchor=(0.0, 0.5), length=2.0, position=(0.0, 0.0),
                                yaw=0.0, force=f)
    w.step(0.0, 0.0, thr)
    sag = LAM_G * TC.ceiling_sag  # 0.5886 * 0.3 = 0.177 N pulling off the ceiling
    assert tether.normal_pull == pytest.approx(sag, rel=1e-12)
    assert w.normal_force == pytest.approx(f - R.mass * G - sag, rel=1e-6)


def test_lumped_floor_drag_opposes_motion():
    length, v = 3.0, 0.06
    w, tether, _ = make_world("lumped", 0, anchor=(-1.0, 0.0), length=length,
                              position=(0.0, 0.0), yaw=0.0)
    for _ in range(int(1.0 / DT)):
        w.step(v / R.max_wheel_speed, v / R.max_wheel_speed, 0.0)
    # half the cable's Coulomb friction, mu_c lambda g (l/2) = 0.4 * 0.5886 * 1.5 = 0.353 N,
    # times v / (v + drag_speed) = 0.06 / 0.07: 0.303 N against the motion (+x)
    expected = TC.friction * LAM_G * length / 2 * v / (v + TC.drag_speed)
    fx, fy = tether.pull
    assert fx == pytest.approx(-expected, rel=0.02)
    assert abs(fy) < 1e-3 * expected
    assert tether.extension == 0.0


# ---------------------------------------------------------------------- chain robustness
@pytest.mark.parametrize("inclination", [0, 90])
def test_chain_stays_finite_and_bounded_driving_back_and_forth(inclination):
    # 60 s of strokes at full speed along x: 8 s out (1.44 m), then 16 s (2.9 m) back and forth,
    # each one past the 1.3 m cable's reach, stalled against it for seconds
    length, anchor = 1.3, (0.0, 0.5)
    fc = critical_force(R.mass, R.mu_static, math.radians(inclination))
    w, tether, thr = make_world("chain", inclination, anchor=anchor, length=length,
                                position=(0.0, 0.0), yaw=0.0, force=1.5 * fc)
    max_speed = max_ext = max_chord = 0.0
    stroke = int(16.0 / DT)
    for i in range(int(60.0 / DT)):
        s = 1.0 if ((i + stroke // 2) // stroke) % 2 == 0 else -1.0
        w.step(s, s, thr)
        for link in tether.links:
            vx, vy = link.velocity
            max_speed = max(max_speed, math.hypot(vx, vy))
        max_ext = max(max_ext, tether.extension)
        max_chord = max(max_chord, math.dist(tether.point, anchor))
    px, py = tether.pull
    assert all(math.isfinite(c) for c in (px, py, *w.robot.position, max_speed))
    assert max_chord > length - 0.01  # the strokes did reach the taut cable
    assert max_chord < length + 1e-3  # and it held
    assert max_speed < 3.0  # links whip when a taut cable is released; measured 1.4, 1.8 m/s
    assert max_ext < 0.025  # half the overstretch limit; measured 6 mm (floor), 18 mm (wall)
    assert not w.detached
