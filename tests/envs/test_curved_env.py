"""The curved-surface presets and ``surface="cylinder"``: the env's contracts (checkers, spaces,
determinism, pickling) as for the flat presets (test_api.py), the local tilt the IMU and F_ref
see, the validation of the new fields, and the three-wheel effect in an episode."""

import math
import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import vortex_env
from baselines import PIDPolicy
from train.evaluate import make_env
from vortex_env.envs.observation import SIZE
from vortex_env.physics.adhesion import critical_force, reference_force
from vortex_env.scenarios import ScenarioConfig

CURVED = ("fuselage-sawtooth", "fuselage-pulse", "pipe-sawtooth")
COS_ALPHA = 20  # observation entry: cos(alpha) from the IMU
#: the ideal robot (ScenarioConfig's fidelity field, docs/API.md):
#: the tests below that use it check the curved-surface model itself, by hand values of the
#: ideal robot (no spin-up hold at the start, no servo mismatch)
IDEAL = {"fidelity": "ideal"} if "fidelity" in ScenarioConfig.__dataclass_fields__ else {}


def test_the_curved_presets_are_registered():
    assert set(CURVED) <= set(vortex_env.SCENARIOS)


def test_flat_stays_the_default_surface():
    assert ScenarioConfig().surface == "flat"
    for name in ("paper-sawtooth-ceiling", "paper-pulse-floor", "wall-sawtooth", "wall-pulse"):
        assert vortex_env.SCENARIOS[name].surface == "flat"


def test_the_fuselage_is_outside_a_horizontal_cylinder_and_the_pipe_inside_one():
    fus = vortex_env.SCENARIOS["fuselage-pulse"]
    assert (fus.surface, fus.radius, fus.cylinder_axis, fus.cylinder_side) == \
        ("cylinder", 1.88, "horizontal", "outside")
    pipe = vortex_env.SCENARIOS["pipe-sawtooth"]
    assert (pipe.cylinder_side, pipe.radius) == ("inside", 0.6)


@pytest.mark.parametrize("name", CURVED)
def test_gymnasium_and_sb3_checkers_pass(name):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gym_check_env(make_env(name).unwrapped, skip_render_check=True)
        sb3_check_env(make_env(name).unwrapped, warn=True)


def _rollout(env, seed, steps):
    obs, info = env.reset(seed=seed)
    env.action_space.seed(seed)
    out = [obs]
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        out += [obs, np.array([r, info["normal_force"], info["wheels_lifted"]])]
        if term or trunc:
            obs, info = env.reset()
    return out


@pytest.mark.parametrize("name", CURVED)
def test_the_curved_presets_have_the_flat_spaces(name):
    env = make_env(name)
    assert env.observation_space.shape == (SIZE,) and env.action_space.shape == (2,)


@pytest.fixture(scope="module")
def seed_3_rollout():
    """``rollout(name)``: the 300 random-action steps of seed 3 on preset ``name``, run once."""
    cache = {}

    def rollout(name):
        if name not in cache:
            cache[name] = _rollout(make_env(name), 3, 300)
        return cache[name]

    return rollout


@pytest.mark.parametrize("name", CURVED)
def test_same_seed_same_episode(name, seed_3_rollout):
    a, b = seed_3_rollout(name), _rollout(make_env(name), 3, 300)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))


@pytest.mark.parametrize("name", CURVED)
def test_another_seed_another_episode(name, seed_3_rollout):
    a, c = seed_3_rollout(name), _rollout(make_env(name), 4, 300)
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))


@pytest.mark.parametrize("name", CURVED)
def test_a_pickled_curved_env_continues_the_same(name):
    env = make_env(name)
    env.reset(seed=1)
    clone = pickle.loads(pickle.dumps(env))
    assert _rollout(env, 5, 100)[-1].tolist() == _rollout(clone, 5, 100)[-1].tolist()


def _fuselage_sawtooth_start():
    """``(env, obs, info)`` at the reset of the noiseless ideal fuselage-sawtooth: area 0.6 x
    0.2 m at the origin, its centre y_c = 0.1 m at 110 deg from the crown. The sawtooth starts
    on line 1 at y = 0.025 m, 0.075 m below the centre: alpha = 110 deg + 0.075 / 1.88 rad =
    110 + 2.2857 = 112.2857 deg."""
    env = make_env("fuselage-sawtooth", noise=False, **IDEAL)
    obs, info = env.reset(seed=0)
    return env, obs, info


def test_the_surface_inclination_at_the_start_is_the_local_tilt():
    env, _, info = _fuselage_sawtooth_start()
    alpha = math.radians(110) + 0.075 / 1.88
    assert math.degrees(alpha) == pytest.approx(112.2857, abs=1e-4)
    assert env.unwrapped.world.surface.inclination_at(*info["position"]) == \
        pytest.approx(alpha, abs=1e-12)


def test_the_imu_reads_the_local_tilt():
    # without noise the IMU's cos(phi) cos(theta) = cos(alpha) = -sin(22.2857 deg) = -0.37923
    _, obs, _ = _fuselage_sawtooth_start()
    assert obs[COS_ALPHA] == pytest.approx(-0.37923, abs=1e-5)


def test_f_ref_reads_the_local_tilt():
    # F_ref = 1.66 (m g / mu_s sin(alpha) - m g cos(alpha)) = 1.66 (36.1335 * 0.92530 + 21.6801
    # * 0.37923) = 1.66 (33.4345 + 8.2217) = 69.149 N
    _, _, info = _fuselage_sawtooth_start()
    alpha = math.radians(110) + 0.075 / 1.88
    f_ref = reference_force(critical_force(2.21, 0.6, alpha), 0.66)
    assert f_ref == pytest.approx(69.149, abs=1e-3)
    assert info["adhesion_ref"] == pytest.approx(f_ref, abs=1e-6)


def test_the_fan_at_full_throttle_falls_short_of_that_f_ref():
    # the fan cannot give it: 70 N * 0.78992 (the skirt factor) = 55.2941 N at full throttle
    _, _, info = _fuselage_sawtooth_start()
    assert info["throttle"] == 1.0 and info["adhesion_force"] == pytest.approx(55.2941, abs=1e-3)


def test_the_normal_force_takes_the_weight_and_the_cable_at_their_inclinations():
    # the normal force is F_VA + m g cos(alpha) - the cable's pull off the surface, which the
    # lumped tether takes at the area centre's inclination (110 deg): 0.3 m of 0.06 kg/m cable
    # hanging, 0.06 * 9.81 * cos(70 deg) * 0.3 = 0.06039 N: 55.2941 - 21.6801 * 0.37923
    # - 0.06039 = 47.0121 N
    _, _, info = _fuselage_sawtooth_start()
    assert info["normal_force"] == pytest.approx(47.0121, abs=1e-3)


def test_a_vertical_cylinder_is_a_wall_everywhere():
    env = gym.make("vortex_env:VortexSawtooth-v0", surface="cylinder", radius=3.0,
                   cylinder_axis="vertical", tether="none")
    _, info = env.reset(seed=0)
    # a vertical axis: a wall everywhere, F_ref = 1.66 m g / mu_s = 59.982 N (IMU noise aside)
    assert info["adhesion_ref"] == pytest.approx(59.98, abs=0.3)


@pytest.mark.parametrize("kwargs, name", [
    ({"radius": 0.1}, "radius"), ({"cylinder_axis": "slanted"}, "cylinder_axis"),
    ({"cylinder_side": "top"}, "cylinder_side"), ({"area_angle_deg": 200.0}, "area_angle_deg"),
    ({"surface": "sphere"}, "surface")])
def test_a_bad_cylinder_keyword_is_named(kwargs, name):
    with pytest.raises(ValueError, match=name):
        gym.make("vortex_env:VortexSawtooth-v0", **{"surface": "cylinder", **kwargs})


def test_a_panel_that_does_not_fit_round_the_cylinder_names_the_least_radius():
    # the unrolled panel (the pulse's lines at y = 0.15 .. 0.75 m plus 0.6 m margins: 1.8 m
    # round) does not fit round a 0.25 m pipe (1.571 m): named, with the least radius,
    # 1.8 / (2 pi) = 0.2865 m
    with pytest.raises(ValueError, match=r"radius=0.25 .*allowed >= 0.286"):
        gym.make("vortex_env:VortexPulse-v0", surface="cylinder", radius=0.25)
    gym.make("vortex_env:VortexPulse-v0", surface="cylinder", radius=0.29)  # fits


#: the error of an inclination_deg given beside surface="cylinder": a cylinder's local
#: inclination follows from area_angle_deg and the position, so it would be ignored
CYLINDER_INCLINATION = r"inclination_deg=90(\.0)? .*surface='cylinder'.*area_angle_deg"


@pytest.mark.parametrize("make", [
    lambda: gym.make("vortex_env:VortexSawtooth-v0", surface="cylinder", inclination_deg=90.0),
    lambda: make_env("pipe-sawtooth", inclination_deg=90),
    lambda: ScenarioConfig(surface="cylinder", inclination_deg=90.0),
], ids=["make", "preset", "ScenarioConfig"])
def test_an_inclination_given_on_a_cylinder_is_an_error_naming_both(make):
    with pytest.raises(ValueError, match=CYLINDER_INCLINATION):
        make()


def test_an_inclination_given_on_a_cylinder_in_reset_options_is_an_error():
    env = make_env("wall-sawtooth", surface="cylinder")
    with pytest.raises(ValueError, match=CYLINDER_INCLINATION):
        env.reset(seed=0, options={"inclination_deg": 90.0})


def test_a_flat_presets_own_inclination_is_not_one_given():
    env = make_env("wall-sawtooth", surface="cylinder")  # the preset's 90 deg is not given
    assert env.unwrapped.scenario.inclination_deg is None
    assert env.unwrapped.scenario.alpha == pytest.approx(math.pi / 2)  # area_angle_deg 90


def test_reset_options_may_switch_a_cylinder_to_an_inclined_flat_panel():
    env = make_env("wall-sawtooth", surface="cylinder")
    env.reset(seed=0, options={"surface": "flat", "inclination_deg": 45.0})
    assert env.unwrapped.scenario.alpha == pytest.approx(math.pi / 4)


def test_flat_is_the_ceiling_unless_an_inclination_is_given():
    assert ScenarioConfig().inclination_deg == 180.0
    assert make_env("pipe-sawtooth", surface="flat").unwrapped.scenario.inclination_deg == 180.0


def test_the_turns_slide_warning_names_a_cylinders_least_favourable_inclination():
    """145 deg from the pipe's top is 35 deg at the area's centre, and its lower line is at
    32.6 deg, inside the band where sliding friction at F_ref cannot hold the robot with
    K = 0.66 (26.6 to 40.7 deg)."""
    with pytest.warns(UserWarning, match=r"the local inclination 32.6\d deg .* k_comp=0.66"):
        make_env("pipe-sawtooth", area_angle_deg=145.0, k_comp=0.66)


def test_the_pid_on_the_fuselage_sawtooth_stays_on_four_wheels():
    """The paper's Section III: along the axis (the sawtooth's lines, no turns) a rigid chassis
    keeps four wheels down."""
    env = make_env("fuselage-sawtooth", **IDEAL)
    policy = PIDPolicy(env)
    obs, _ = env.reset(seed=0)
    lifted = []
    for _ in range(3000):  # the first line and its return
        obs, _, term, trunc, info = env.step(policy.predict(obs)[0])
        lifted.append(info["wheels_lifted"])
        assert not (term or trunc)
    assert max(lifted) == 0


def test_the_pid_on_the_fuselage_pulse_lifts_one_wheel_in_the_corner_turns():
    """The paper's Section III: turning in place through 45 deg a rigid chassis does not keep
    four wheels down."""
    env = make_env("fuselage-pulse", **IDEAL)
    policy = PIDPolicy(env)
    obs, _ = env.reset(seed=0)
    lifted = []
    while True:
        obs, _, term, trunc, info = env.step(policy.predict(obs)[0])
        lifted.append(info["wheels_lifted"])
        if term or trunc:
            break
    assert lifted.count(1) > 10  # three wheels for more than 0.2 s in the corner turn


def test_the_pipe_presets_k_holds_a_skidding_robot_on_every_point_of_its_path():
    """pipe-sawtooth's K = 1: sliding friction at F_ref exceeds the in-plane pull
    (physics.adhesion.sliding_margin, the SPEC's mu 0.6 / 0.5) by 1.80 N or more at every
    trajectory point. The least is at the lowest inclination, the lower scan line's, 45 deg
    - 0.025 m / 0.6 m = 42.613 deg (with the paper's K = 0.66: 0.36 N there, less than the
    friction field's 1-sigma 0.45 N, and the calibrated PID slides down the pipe,
    docs/REPRODUCTION.md)."""
    from vortex_env.physics.adhesion import sliding_margin

    env = make_env("pipe-sawtooth").unwrapped
    env.reset(seed=0)
    surface, r, sc = env.world.surface, env.physics_cfg.robot, env.scenario
    alphas = [surface.inclination_at(x, y) for x, y in env.trajectory.points]
    assert math.degrees(min(alphas)) == pytest.approx(42.613, abs=1e-3)

    def margin(alpha, k):
        return sliding_margin(r.mass, r.mu_static, r.mu_kinetic, alpha, k)

    assert sc.k_comp == 1.0
    assert min(margin(a, sc.k_comp) for a in alphas) == pytest.approx(1.80, abs=0.01)
    assert margin(min(alphas), 0.66) == pytest.approx(0.36, abs=0.01)


def test_the_frame_shades_the_unrolled_fuselage_by_its_inclination():
    """fuselage-pulse: the area's centre (y_c = 0.3 m) at 110 deg; the panel spans the path's
    bounding box plus 0.6 m. At the panel's left edge (no grid line, area or path there), a
    pixel row at surface y has the shade of alpha(y) = 110 deg - (y - 0.3) / 1.88 rad: lighter
    above (towards the side, 90 deg), darker below (towards the belly)."""
    from vortex_env.envs.render.curved import shade

    env = make_env("fuselage-pulse", render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    view = env.unwrapped._renderer.view
    x0 = env.unwrapped.panel[0] + 0.03  # 3 cm in from the panel's left edge [m]
    colours = []
    for y in (0.85, -0.15):  # alpha = 110 - 16.76 = 93.2 deg and 110 + 13.71 = 123.7 deg
        # (between the 0.1 m grid lines)
        alpha = 110.0 - math.degrees((y - 0.3) / 1.88)
        u, v = (round(c) for c in view.px(x0, y))
        pixel = frame[v, u].astype(int)
        assert np.abs(pixel - np.array(shade(alpha))).max() <= 3, (y, alpha, pixel)
        colours.append(pixel.sum())
    assert colours[0] > colours[1] + 30  # the belly side is darker
    # a flat panel keeps its one colour (layout.C["panel"])
    from vortex_env.envs.render.layout import C

    flat = make_env("wall-pulse", render_mode="rgb_array")
    flat.reset(seed=0)
    frame = flat.render()
    view = flat.unwrapped._renderer.view
    u, v = (round(c) for c in view.px(flat.unwrapped.panel[0] + 0.03, 0.85))
    assert tuple(frame[v, u]) == C["panel"]
