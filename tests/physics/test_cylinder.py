"""The robot on a cylinder in pymunk (cylinder.py, World): gravity from the local inclination, the
normal force and sliding at the crown, side and belly against the flat panel of the same
inclination, and the chassis warp in the world's wheel loads. Numbers by hand in the comments:
m = 2.21 kg, g = 9.81 m/s^2 (m g = 21.6801 N), mu_k = 0.5, fuselage R = 1.88 m, skirt factor
0.78992 (test_curved.py)."""

import math

import numpy as np
import pytest

from vortex_env.config import G, PhysicsConfig
from vortex_env.physics.curved import adhesion_factor, wheel_loads
from vortex_env.physics.cylinder import CylinderSurface
from vortex_env.physics.surface import Surface
from vortex_env.physics.world import World

CFG = PhysicsConfig()
ROB = CFG.robot
DT = CFG.sim.control_dt
R = 1.88
ETA = adhesion_factor(R, CFG.curvature.skirt_half_width, CFG.curvature.skirt_gap)  # 0.78992
MG = ROB.mass * G  # 21.6801 N
QUARTER = R * math.pi / 2  # arc from the side to the crown or the belly [m]


def fuselage(side="outside", area_angle_deg=90.0, axis="horizontal"):
    return CylinderSurface(radius=R, axis=axis, side=side,
                           area_angle=math.radians(area_angle_deg), center=(0.0, 0.0))


@pytest.mark.parametrize("y, alpha, g", [
    (0.0, 90, (0.0, -G, 0.0)),  # side: a wall
    (QUARTER, 0, (0.0, 0.0, G)),  # up to the crown: a floor
    (-QUARTER, 180, (0.0, 0.0, -G)),  # down to the belly
    (QUARTER / 2, 45, (0.0, -6.93672, 6.93672)),  # 45 deg above the side: g sin 45 along -y
], ids=["side", "crown", "belly", "45deg"])
def test_gravity_round_a_fuselage(y, alpha, g):
    s = fuselage()  # area centre (y = 0) on the side
    assert s.inclination_at(0.3, y) == pytest.approx(math.radians(alpha), abs=1e-12)
    assert s.gravity_at(0.3, y) == pytest.approx(g, abs=1e-5)


def test_past_the_crown_the_slope_reverses():
    assert fuselage().gravity_at(0.0, 1.5 * QUARTER)[1] == pytest.approx(G * math.sin(math.pi / 4))


def test_inside_a_pipe_upwards_leads_to_a_ceiling_and_downwards_to_a_floor():
    p = fuselage(side="inside")
    assert p.inclination_at(0.0, QUARTER) == pytest.approx(math.pi)
    assert p.inclination_at(0.0, -QUARTER) == pytest.approx(0.0, abs=1e-12)


def test_a_vertical_axis_is_a_wall_everywhere():
    t = fuselage(axis="vertical", area_angle_deg=10.0)  # a tank
    assert t.gravity_at(5.0, -3.0) == (0.0, -G, 0.0) and not t.varies


def world_at(surface, y, throttle, yaw=0.0):
    w = World(CFG, surface)
    w.reset((0.0, y), yaw, throttle)
    return w


#: crown, side and belly: arc position y, the inclination there and the normal force by hand
CROWN_SIDE_BELLY = pytest.mark.parametrize("y, alpha_deg, hand", [
    (QUARTER, 0.0, 61.2457),  # crown: N = 0.78992 * 50.0879 + 21.6801 = 39.5656 + 21.6801
    (0.0, 90.0, 39.5656),  # side: N = F_VA
    (-QUARTER, 180.0, 17.8855),  # belly: N = 39.5656 - 21.6801
])
THROTTLE = 0.8  # flat: F = 70 * 0.8^1.5 = 50.0879 N; on the fuselage 0.78992 of it


def _flat_twin(w, alpha_deg):
    """A flat panel at ``alpha_deg`` with the fan's force of ``w``, reset at the origin."""
    flat = World(CFG, Surface.from_degrees(alpha_deg))
    flat.reset((0.0, 0.0), 0.0, flat.edf.throttle_for(w.edf.force))
    return flat


@CROWN_SIDE_BELLY
def test_the_fan_gives_the_skirt_factor_of_its_flat_force(y, alpha_deg, hand):
    w = world_at(fuselage(), y, THROTTLE)
    assert w.edf.force == pytest.approx(ETA * 50.0879, abs=1e-3)


@CROWN_SIDE_BELLY
def test_normal_force_at_crown_side_and_belly_by_hand(y, alpha_deg, hand):
    assert world_at(fuselage(), y, THROTTLE).normal_force == pytest.approx(hand, abs=1e-3)


@CROWN_SIDE_BELLY
def test_normal_force_at_crown_side_and_belly_is_the_flat_panels(y, alpha_deg, hand):
    w = world_at(fuselage(), y, THROTTLE)
    assert w.normal_force == pytest.approx(_flat_twin(w, alpha_deg).normal_force, abs=1e-9)


@CROWN_SIDE_BELLY
def test_along_the_axis_the_wheels_share_the_normal_force_as_on_the_flat_panel(y, alpha_deg, hand):
    w = world_at(fuselage(), y, THROTTLE)
    assert w.robot.wheel_loads == pytest.approx(_flat_twin(w, alpha_deg).robot.wheel_loads,
                                                abs=1e-9)


@CROWN_SIDE_BELLY
def test_held_with_zero_command_at_crown_side_and_belly_the_robot_stays(y, alpha_deg, hand):
    w = world_at(fuselage(), y, THROTTLE)
    for _ in range(int(1.0 / DT)):  # held with zero command: crown and belly have no
        w.step(0.0, 0.0, THROTTLE)  # in-plane gravity, and on the side F_VA > F_c = 36.13 N
    assert math.hypot(w.robot.position[0], w.robot.position[1] - y) < 1e-3


def slide_acceleration(world, steps):
    y0 = world.robot.position[1]
    ys = []
    for _ in range(steps):
        world.step(0.0, 0.0, world.edf.throttle)
        ys.append(world.robot.position[1] - y0)
    t = DT * np.arange(1, steps + 1)
    return -2 * np.polyfit(t[3:], np.array(ys)[3:], 2)[0]


def test_sliding_down_the_side_at_the_flat_walls_rate():
    # throttle 0.6: flat F = 70 * 0.6^1.5 = 32.5332 N, on the fuselage 25.6985 N < F_c (36.13):
    # the robot slides at g - mu_k F_VA / m = 9.81 - 0.5 * 25.6985 / 2.21 = 3.99583 m/s^2 at
    # the side, and as it slides below the side the normal force drops (m g cos(alpha) < 0):
    # over the 0.2 s fitted it falls ~6 cm, 1.9 deg, so the mean rate is within ~2 %
    w = world_at(fuselage(), 0.0, 0.6)
    acc = slide_acceleration(w, 10)
    assert acc == pytest.approx(9.81 - 0.5 * 25.6985 / 2.21, rel=0.03)
    flat = World(CFG, Surface.from_degrees(90))
    flat.reset((0.0, 0.0), 0.0, flat.edf.throttle_for(w.edf.force))
    flat_acc = slide_acceleration(flat, 10)
    assert flat_acc == pytest.approx(3.99583, rel=0.03)
    assert acc > flat_acc  # it slides faster on the fuselage: the inclination grows below
    # on a 1 km cylinder the inclination hardly changes: the flat wall's slide to 0.3 %
    big = CylinderSurface(radius=1000.0, area_angle=math.pi / 2)
    w = World(CFG, big)
    w.reset((0.0, 0.0), 0.0, w.edf.throttle_for(flat.edf.force))
    assert slide_acceleration(w, 10) == pytest.approx(flat_acc, rel=0.003)


def test_an_oblique_heading_lifts_a_wheel_in_the_world():
    # side of the fuselage, yaw 45 deg: the world's loads are the pure function's with the
    # robot's own inputs (N, gravity's in-plane part in the body frame), FL lifted
    w = world_at(fuselage(), 0.0, 0.9, yaw=math.pi / 4)
    c = s = math.sqrt(0.5)
    n = w.normal_force
    expected = wheel_loads(R, "outside", ROB.wheel_a, ROB.wheel_b, math.pi / 4, n,
                           (s * -MG, c * -MG), ROB.com_height, CFG.curvature.wheel_stiffness)
    assert w.robot.wheel_loads == pytest.approx(expected, abs=1e-9)
    assert w.robot.lifted == [True, False, False, False] and w.robot.n_lifted == 1
    # the friction limits follow the loads: mu_s N_i, 0 on the lifted wheel
    assert w.robot._max_force == pytest.approx([ROB.mu_static * x for x in expected], abs=1e-9)
    # along the axis all four are down
    assert world_at(fuselage(), 0.0, 0.9).robot.n_lifted == 0


def test_a_cylinder_world_pickles_and_steps_the_same():
    import pickle

    w = world_at(fuselage(), 0.1, 0.85, yaw=0.6)
    clone = pickle.loads(pickle.dumps(w))
    for world in (w, clone):
        for _ in range(20):
            world.step(0.4, -0.2, 0.85)
    assert w.robot.position == clone.robot.position
    assert w.robot.wheel_loads == clone.robot.wheel_loads


def test_bad_cylinders_are_named():
    for kwargs, name in (({"radius": 0.1}, "radius"), ({"radius": R, "axis": "diagonal"},
                                                        "cylinder_axis"),
                         ({"radius": R, "side": "under"}, "cylinder_side")):
        with pytest.raises(ValueError, match=name):
            CylinderSurface(**kwargs)
