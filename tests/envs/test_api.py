"""The Gymnasium and stable-baselines3 contracts of both env ids."""

import math
import pickle
import warnings

import cloudpickle
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import vortex_env
from vortex_env.envs.observation import SIZE

IDS = ["vortex_env:VortexSawtooth-v0", "vortex_env:VortexPulse-v0"]
INFO_KEYS = ("position", "yaw", "speed", "reference", "cross_track_error", "tracking_error",
             "heading_error", "segment", "scan", "adhesion_force", "adhesion_ref", "throttle",
             "normal_force", "coverage", "tether_force", "tether_twist", "rewards",
             "termination_reason")


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_and_sb3_checkers_pass_without_warnings(env_id):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = gym.make(env_id)
        gym_check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(gym.make(env_id).unwrapped, warn=True)


@pytest.mark.parametrize("env_id", IDS)
def test_the_observation_space_is_float32_of_the_observation_size(env_id):
    env = gym.make(env_id)
    assert env.observation_space.shape == (SIZE,) and env.observation_space.dtype == np.float32


@pytest.mark.parametrize("env_id", IDS)
def test_the_action_space_has_two_wheel_commands_and_a_throttle_with_the_adhesion_agent(env_id):
    assert gym.make(env_id).action_space.shape == (2,)
    assert gym.make(env_id, adhesion="agent").action_space.shape == (3,)


@pytest.mark.parametrize("env_id", IDS)
def test_reset_info_has_every_documented_key(env_id):
    _, info = gym.make(env_id).reset(seed=0)
    for key in INFO_KEYS:
        assert key in info, key


@pytest.mark.parametrize("env_id", IDS)
def test_step_info_has_the_reward_terms(env_id):
    env = gym.make(env_id)
    env.reset(seed=0)
    _, _, _, _, info = env.step(env.action_space.sample())
    assert set(info["rewards"]) >= {"tracking", "heading", "coverage", "terminal"}


def test_info_values_at_reset():
    """paper-sawtooth-ceiling: area 0.6 x 0.1 m at (0, 0), zeta 0.05 m, so line 1 is y = 0.025;
    A1'' = A1 - (P_offset + S_offset) = (0 - 0.15 - 0.30, 0.025) = (-0.45, 0.025), the next
    waypoint A1' = (-0.15, 0.025) is straight ahead along +x: yaw 0 (SPEC §5, §7)."""
    env = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal")
    u = env.unwrapped
    _, info = env.reset(seed=0)
    np.testing.assert_allclose(u.path.waypoints[0], (-0.45, 0.025), atol=1e-12)
    np.testing.assert_allclose(info["position"], (-0.45, 0.025), atol=1e-12)  # true state
    assert info["yaw"] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_array_equal(info["reference"], u.trajectory.points[0])
    np.testing.assert_allclose(info["reference"], (-0.45, 0.025), atol=1e-12)
    # the robot sits on p_ref: no tracking, cross-track or heading error
    assert info["tracking_error"] == pytest.approx(0.0, abs=1e-12)
    assert info["cross_track_error"] == pytest.approx(0.0, abs=1e-12)
    assert info["heading_error"] == 0.0
    assert info["speed"] == 0.0 and info["coverage"] == 0.0
    assert info["termination_reason"] is None


def test_info_values_after_ten_steps_of_the_pause():
    """The "time" reference: one trajectory point per control step; points 1-50 are the 1 s
    pause at A1'' (T_p / T_s = 1 / 0.02 = 50 repeats)."""
    env = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal")
    u = env.unwrapped
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(10):
        _, _, term, trunc, info = env.step(rng.uniform(-0.3, 0.3, 2).astype(np.float32))
        assert not (term or trunc)
    np.testing.assert_array_equal(info["reference"], u.trajectory.points[10])
    np.testing.assert_allclose(info["reference"], (-0.45, 0.025), atol=1e-12)
    assert info["segment"] == "pause" and info["scan"] is False
    assert info["tracking_error"] == pytest.approx(
        math.hypot(*(info["position"] - info["reference"])), abs=1e-12)
    assert info["tracking_error"] > 0.0  # the random wheels moved it off A1''
    assert info["time"] == pytest.approx(10 * 0.02) and info["step"] == 10


def test_info_tether_force_is_zero_without_a_tether():
    env = gym.make("vortex_env:VortexSawtooth-v0", tether="none")
    _, info = env.reset(seed=0)
    assert info["tether_force"] == 0.0
    for _ in range(5):
        _, _, _, _, info = env.step(np.array([0.3, 0.1], dtype=np.float32))
        assert info["tether_force"] == 0.0  # no cable


def test_info_tether_force_at_rest_on_the_ceiling_is_the_hanging_cable():
    # lumped, at rest on the ceiling: no in-plane gravity (sin 180 deg = 0) and no drag; the
    # pull is the ceiling_sag = 0.3 m of 0.06 kg/m cable hanging off: 0.3 * 0.06 * 9.81 N
    with_cable = gym.make("vortex_env:VortexSawtooth-v0")
    assert with_cable.reset(seed=0)[1]["tether_force"] == pytest.approx(0.17658, abs=1e-9)


def test_the_agents_throttle_action_maps_linearly_to_the_throttle():
    # the third action maps [-1, 1] linearly to throttle [0, 1]: T = (a + 1) / 2
    env = gym.make("vortex_env:VortexSawtooth-v0", adhesion="agent")
    env.reset(seed=0)
    for a, throttle in ((0.0, 0.5), (0.5, 0.75), (-1.0, 0.0), (1.0, 1.0), (-0.2, 0.4)):
        obs, _, _, _, info = env.step(np.array([0.0, 0.0, a], dtype=np.float32))
        assert info["throttle"] == pytest.approx(throttle, abs=1e-7), a
        assert obs[19] == pytest.approx(throttle, abs=1e-7), a  # obs 19: throttle applied


def test_rotated_area_rotates_the_start():
    """area_yaw_deg = 90: the area turns CCW about its origin (0, 0); A1'' (-0.45, 0.025)
    goes to (-0.025, -0.45) = (x cos 90 - y sin 90, x sin 90 + y cos 90), and the first
    segment, +x before, points along +y: yaw pi/2."""
    env = gym.make("vortex_env:VortexSawtooth-v0", area_yaw_deg=90)
    _, info = env.reset(seed=0)
    np.testing.assert_allclose(env.unwrapped.path.waypoints[0], (-0.025, -0.45), atol=1e-12)
    np.testing.assert_allclose(info["position"], (-0.025, -0.45), atol=1e-12)
    assert info["yaw"] == pytest.approx(math.pi / 2, abs=1e-12)
    np.testing.assert_allclose(info["reference"], (-0.025, -0.45), atol=1e-12)
    # A1' = (-0.15, 0.025) rotated: (-0.025, -0.15)
    np.testing.assert_allclose(env.unwrapped.path.waypoints[1], (-0.025, -0.15), atol=1e-12)


def test_registration_defaults_to_the_paper_scenarios():
    saw = gym.make("vortex_env:VortexSawtooth-v0").unwrapped
    pulse = gym.make("vortex_env:VortexPulse-v0").unwrapped
    assert saw.scenario == vortex_env.SCENARIOS["paper-sawtooth-ceiling"]
    assert pulse.scenario == vortex_env.SCENARIOS["paper-pulse-floor"]
    assert {"paper-sawtooth-ceiling", "paper-pulse-floor", "wall-sawtooth",
            "wall-pulse"} <= set(vortex_env.SCENARIOS)


def test_a_misspelt_kwarg_is_named_with_a_suggestion():
    with pytest.raises(ValueError, match="inclinaton_deg.*inclination_deg"):
        gym.make("vortex_env:VortexSawtooth-v0", inclinaton_deg=90)


def test_an_unknown_kwarg_lists_the_envs_own_keywords_too():
    with pytest.raises(ValueError, match="'bogus'. Valid: .*'randomization'.*'render_mode'"):
        gym.make("vortex_env:VortexSawtooth-v0", bogus=1)


def test_an_unknown_scenario_is_named():
    with pytest.raises(ValueError, match="scenario"):
        gym.make("vortex_env:VortexSawtooth-v0", scenario="moon")


def test_an_unknown_reset_option_is_named():
    env = gym.make("vortex_env:VortexSawtooth-v0")
    with pytest.raises(ValueError, match="colour"):
        env.reset(options={"colour": 1})


def test_an_out_of_range_field_is_named():
    with pytest.raises(ValueError, match="inclination_deg"):
        gym.make("vortex_env:VortexSawtooth-v0", inclination_deg=200)


def test_reset_options_change_the_scenario():
    env = gym.make("vortex_env:VortexSawtooth-v0")
    _, info = env.reset(seed=0, options={"scenario": "wall-sawtooth"})
    assert env.unwrapped.scenario.inclination_deg == 90.0
    # wall: F_ref = (m g / mu_s) (K + 1) = 2.21 * 9.81 / 0.6 * 1.66 = 59.982 N (SPEC §2)
    wall = 2.21 * 9.81 / 0.6 * 1.66
    assert wall == pytest.approx(59.98, abs=0.01)
    # F_ref comes from the noisy IMU angles (sigma 0.002 rad; dF/dalpha = 1.66 m g (cos/mu
    # + sin) = 36 N/rad at 90 deg): within 0.3 N, ~4 sigma
    assert info["adhesion_ref"] == pytest.approx(wall, abs=0.3)
    _, info = env.reset(seed=0, options={"inclination_deg": 45.0, "k_comp": 0.66})
    assert env.unwrapped.scenario.inclination_deg == 45.0
    # 45 deg: (m g / mu sin 45 - m g cos 45) * 1.66 = 21.68 * 0.7071 * (1/0.6 - 1) * 1.66
    #  = 16.965 N; dF/dalpha = 68 N/rad here: 0.6 N is ~4 sigma of the IMU noise
    slope = (2.21 * 9.81 / 0.6 * math.sin(math.pi / 4)
             - 2.21 * 9.81 * math.cos(math.pi / 4)) * 1.66
    assert slope == pytest.approx(16.97, abs=0.01)
    assert info["adhesion_ref"] == pytest.approx(slope, abs=0.6)
    # the default K at 45 deg keeps 3 sigma of the 3 % friction field in hand: F_c (K + 1)
    # = m g sin 45 / (mu_k (1 - 3 * 0.03)) - m g cos 45 = 15.330 / 0.455 - 15.330 = 18.362 N
    # (K = 18.362 / F_c - 1 = 18.362 / 10.220 - 1 = 0.797)
    held = 2.21 * 9.81 * math.sin(math.pi / 4) / 0.455 - 2.21 * 9.81 * math.cos(math.pi / 4)
    assert held == pytest.approx(18.36, abs=0.01)
    quiet = gym.make("vortex_env:VortexSawtooth-v0", noise=False)  # exact IMU angles
    _, info = quiet.reset(seed=0, options={"scenario": "wall-sawtooth"})
    assert info["adhesion_ref"] == pytest.approx(wall, abs=1e-6)
    assert quiet.unwrapped.k_comp == 0.66 and quiet.unwrapped.scenario.k_comp is None
    _, info = quiet.reset(seed=0, options={"inclination_deg": 45.0, "k_comp": 0.66})
    assert info["adhesion_ref"] == pytest.approx(slope, abs=1e-6)
    _, info = quiet.reset(seed=0, options={"inclination_deg": 45.0, "k_comp": None})
    assert info["adhesion_ref"] == pytest.approx(held, abs=1e-6)
    assert quiet.unwrapped.k_comp == pytest.approx(held / (slope / 1.66) - 1.0, abs=1e-9)
    _, info = quiet.reset(seed=0, options={"inclination_deg": 0.0})
    assert info["adhesion_ref"] == 0.0  # floor: Eq. 1 negative, clamped to 0 (Eq. 2)


def test_numpy_bools_are_bools():
    env = gym.make("vortex_env:VortexSawtooth-v0", randomize=np.True_, noise=np.False_)
    sc = env.unwrapped.scenario
    assert sc.randomize is True and sc.noise is False  # stored as Python bools
    with pytest.raises(ValueError, match="noise=1 must be a bool"):
        gym.make("vortex_env:VortexSawtooth-v0", noise=1)


def test_reset_options_keep_the_make_keywords():
    env = gym.make("vortex_env:VortexSawtooth-v0", tether="chain", noise=False,
                   adhesion="agent")
    env.reset(seed=0, options={"scenario": "wall-pulse"})
    sc = env.unwrapped.scenario
    assert (sc.path, sc.inclination_deg) == ("pulse", 90.0)  # the new preset's ...
    assert (sc.tether, sc.noise, sc.adhesion) == ("chain", False, "agent")  # ... with the kwargs
    env.reset(seed=0, options={"scenario": "wall-sawtooth", "tether": "none"})
    assert env.unwrapped.scenario.tether == "none"  # an option overrides a make keyword


def test_rejected_reset_options_change_nothing():
    env = gym.make("vortex_env:VortexSawtooth-v0",
                   physics={"tether": {"anchor": (0.3, 0.6), "length": 1.2}})
    first = env.reset(seed=0)[0]
    before = (env.unwrapped.scenario, env.unwrapped.path.waypoints.copy(),
              env.unwrapped.start_pose, env.unwrapped.max_steps)
    with pytest.raises(ValueError, match="tether.length"):
        env.reset(seed=0, options={"area_origin": (3.0, 0.0)})  # start beyond the tether's reach
    with pytest.raises(ValueError, match="zeta"):
        env.reset(options={"inclination_deg": 90.0, "zeta": 0.5})  # lines wider than the area
    u = env.unwrapped
    assert u.scenario == before[0] and np.array_equal(u.path.waypoints, before[1])
    assert (u.start_pose, u.max_steps) == before[2:]
    assert np.array_equal(env.reset(seed=0)[0], first)


def test_bad_actions():
    env = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match="non-finite"):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="must be numbers"):
        env.step(np.array(["0.5", "0.5"]))  # not converted silently
    env.step(np.array([5.0, -5.0]))  # clipped, not an error
    assert env.unwrapped.world.robot.cmd_left == pytest.approx(0.18)


def test_step_after_the_episode_ended_raises():
    env = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal")
    env.reset(seed=0)
    env.unwrapped.max_steps = 2  # truncated at the second step
    assert env.step(np.zeros(2))[3] is False
    assert env.step(np.zeros(2))[3] is True
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(np.zeros(2))  # would pay the last step's terms again
    env.reset(seed=0)
    assert env.step(np.zeros(2))[3] is False


def test_render_fps_is_the_control_rate():
    assert gym.make("vortex_env:VortexSawtooth-v0").metadata["render_fps"] == 50
    env = gym.make("vortex_env:VortexSawtooth-v0", physics={"sim": {"control_dt": 0.05}})
    assert env.metadata["render_fps"] == 20  # 1 / 0.05 s


def _rollout(env, seed, n):
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [obs]
    for _ in range(n):
        obs, r, term, trunc, info = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
        out.append(np.concatenate([obs, [r, info["cross_track_error"], info["throttle"]]]))
        if term or trunc:
            obs, info = env.reset()
    return out


def test_same_seed_same_episode_different_seed_differs():
    a = _rollout(gym.make("vortex_env:VortexSawtooth-v0"), 3, 500)
    b = _rollout(gym.make("vortex_env:VortexSawtooth-v0"), 3, 500)
    c = _rollout(gym.make("vortex_env:VortexSawtooth-v0"), 4, 500)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))


@pytest.mark.parametrize("dumps, loads", [(pickle.dumps, pickle.loads),
                                           (cloudpickle.dumps, cloudpickle.loads)],
                         ids=["pickle", "cloudpickle"])
def test_a_pickled_env_resets_to_the_same_episode(dumps, loads):
    env = gym.make("vortex_env:VortexPulse-v0")
    env.reset(seed=1)
    clone = loads(dumps(env))
    o1, _ = env.reset(seed=5)
    o2, _ = clone.reset(seed=5)
    assert np.array_equal(o1, o2)


def test_a_pickled_env_renders_the_same_frame():
    env = gym.make("vortex_env:VortexPulse-v0", render_mode="rgb_array")
    env.reset(seed=1)
    frame = env.render()
    clone = pickle.loads(pickle.dumps(env))  # the renderer (pygame surfaces) is not copied
    clone.reset(seed=1)
    assert np.array_equal(clone.render(), frame)


@pytest.mark.parametrize("mode", ["sync", "async"])
def test_vector_envs_step(mode):
    venv = gym.make_vec("vortex_env:VortexSawtooth-v0", num_envs=2, vectorization_mode=mode)
    try:
        obs, _ = venv.reset(seed=0)
        assert obs.shape == (2, SIZE)
        obs, rew, term, trunc, _ = venv.step(np.zeros((2, 2), dtype=np.float32))
        assert obs.shape == (2, SIZE) and rew.shape == (2,)
    finally:
        venv.close()


def _check_unclipped_observation(env):
    """The observation before the clip (``_obs_list``): ``_obs`` clips to the space, so
    ``observation_space.contains(obs)`` alone cannot fail. Entries 0-7 (relative positions) are
    clipped to +-R by design; 8-27 have physical ranges that must hold unclipped."""
    space = env.observation_space
    raw = np.array(env.unwrapped._obs_list, dtype=np.float64)
    assert raw.shape == (SIZE,) and np.all(np.isfinite(raw)), raw
    lo, hi = space.low.astype(np.float64), space.high.astype(np.float64)
    out = np.flatnonzero((raw[8:] < lo[8:]) | (raw[8:] > hi[8:])) + 8
    assert out.size == 0, {int(i): raw[i] for i in out}


def test_random_actions_stay_in_the_observation_space():
    env = gym.make("vortex_env:VortexSawtooth-v0", scenario="wall-pulse")
    env.action_space.seed(0)
    obs, _ = env.reset(seed=0)
    _check_unclipped_observation(env)
    for _ in range(2000):
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs) and np.isfinite(r)
        _check_unclipped_observation(env)
        if term or trunc:
            obs, _ = env.reset()
            _check_unclipped_observation(env)


@pytest.mark.parametrize("bad", [-5, "a", 1.5])
def test_a_rejected_seed_changes_nothing(bad):
    env = gym.make("vortex_env:VortexSawtooth-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="seed=.* must be an int >= 0"):
        env.reset(seed=bad, options={"scenario": "paper-pulse-floor"})
    assert env.unwrapped.scenario.path == "sawtooth"  # the options were not applied


def test_a_numpy_integer_seed_is_the_int_seed():
    env = gym.make("vortex_env:VortexSawtooth-v0")
    first = env.reset(seed=0)[0]
    assert np.array_equal(env.reset(seed=np.int64(0))[0], first)


def test_degenerate_settings_are_range_errors():
    for kw, match in (({"zeta": 1e-7}, r"zeta=1e-07 is out of range; allowed \[0.005"),
                      ({"v_scan": 1e-9}, r"v_scan=1e-09 is out of range; allowed \[0.001"),
                      ({"physics": {"sim": {"gravity": 0}}}, "sim.gravity=0 is out of range"),
                      ({"physics": {"tether": {"length": 0.931}}},
                       "plus 0.1 m to the attachment point")):
        with pytest.raises(ValueError, match=match):
            gym.make("vortex_env:VortexSawtooth-v0", **kw)


def test_randomized_mass_keeps_the_robot_valid():
    env = gym.make("vortex_env:VortexSawtooth-v0", randomize=True, randomization={"mass": 0.9})
    for seed in range(60):  # a light draw must keep edf_mass < mass
        _, info = env.reset(seed=seed)
        assert 0.1 * 2.21 <= info["randomized"]["mass"] <= 1.9 * 2.21


def test_domain_randomisation_reaches_the_physics():
    """RandomizationConfig defaults: mass x U(0.95, 1.05), EDF f_max x U(0.9, 1.1). The sampled
    values are the episode's config, the pymunk bodies' mass and the fan's force curve."""
    from vortex_env.config import PhysicsConfig

    env = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal", randomize=True, tether="none")
    u = env.unwrapped
    f_ref0 = 2.21 * 9.81 * 1.66  # nominal F_ref on the ceiling: the robot's own model [N]
    drawn = []
    for seed in (0, 1):
        _, info = env.reset(seed=seed)
        rnd = info["randomized"]
        mass, f_max = rnd["mass"], rnd["edf_f_max"]
        assert 2.21 * 0.95 <= mass <= 2.21 * 1.05
        assert 70.0 * 0.9 <= f_max <= 70.0 * 1.1
        assert 0.6 * 0.85 <= rnd["mu_static"] <= 0.6 * 1.15
        assert rnd["mu_kinetic"] == pytest.approx(rnd["mu_static"] * 0.5 / 0.6)  # one factor
        assert u.episode_physics.robot.mass == mass and u.episode_physics.edf.f_max == f_max
        assert u.episode_physics.robot.mu_static == rnd["mu_static"]
        # the dynamic pymunk bodies (chassis + 4 wheels) weigh the sampled mass
        bodies = sum(b.mass for b in u.world.space.bodies if b.body_type == 0)
        assert bodies == pytest.approx(mass, rel=1e-9)
        # the fan starts at the throttle whose steady force is F_ref on the sampled curve:
        # T = (F_ref / f_max)^(1 / 1.5)
        assert info["throttle"] == pytest.approx((f_ref0 / f_max) ** (2 / 3), rel=1e-9)
        assert info["adhesion_force"] == pytest.approx(f_ref0, rel=1e-9)
        # ceiling: N = F_VA + m g cos(180 deg) = F_ref - m_sampled g
        assert info["normal_force"] == pytest.approx(f_ref0 - mass * 9.81, rel=1e-9)
        drawn.append((mass, f_max))
    assert drawn[0][0] != drawn[1][0] and drawn[0][1] != drawn[1][1]
    _, info = env.reset(seed=0)
    assert (info["randomized"]["mass"], info["randomized"]["edf_f_max"]) == drawn[0]
    plain = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal", tether="none")
    _, info = plain.reset(seed=0)
    assert "randomized" not in info
    assert plain.unwrapped.episode_physics == PhysicsConfig().ideal()
    bodies = sum(b.mass for b in plain.unwrapped.world.space.bodies if b.body_type == 0)
    assert bodies == pytest.approx(2.21, rel=1e-9)
    assert info["throttle"] == pytest.approx((f_ref0 / 70.0) ** (2 / 3), rel=1e-9)


def test_wrong_types_of_make_arguments_are_named():
    for kw, match in (({"scenario": ["wall-pulse"]}, "scenario=.* must be a preset name"),
                      ({"obstacles": 5}, "obstacles=5 must be a sequence of dicts"),
                      ({"path_kind": "zigzag"}, "path_kind='zigzag'; choose one of")):
        with pytest.raises(ValueError, match=match):
            vortex_env.envs.VortexClimbEnv(**kw)


def test_reset_info_has_the_reward_terms_of_a_step_at_zero():
    env = gym.make("vortex_env:VortexSawtooth-v0")
    _, info = env.reset(seed=0)
    _, _, _, _, step_info = env.step(env.action_space.sample())
    assert set(info["rewards"]) == set(step_info["rewards"]) and len(info["rewards"]) == 11
    assert all(v == 0.0 for v in info["rewards"].values())
    assert set(info) - {"randomized"} == set(step_info)  # the same keys at reset and step


def _episode(actions, **kw):
    env = gym.make("vortex_env:VortexSawtooth-v0", **kw)
    env.reset(seed=3)
    out = []
    for a in actions:
        obs, r, *_ = env.step(a)
        out.append((obs.tobytes(), r))
    return out


def test_an_action_of_another_dtype_gives_the_episode_of_its_float32_copy():
    rng = np.random.default_rng(0)
    a64 = [rng.uniform(-1, 1, 2) for _ in range(30)]  # float64, not float32-representable
    ref = _episode([a.astype(np.float32) for a in a64])
    assert _episode(a64) == ref
    assert _episode([a.tolist() for a in a64]) == ref  # lists of Python floats
    assert _episode([a.astype(np.longdouble) for a in a64]) == ref
    # clipped before the rounding: a huge finite float64 is +-1, not inf
    assert _episode([np.array([1e300, -1e300])]) == _episode([np.array([1, -1], np.float32)])
    env = gym.make("vortex_env:VortexSawtooth-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="non-finite"):
        env.step(np.array([np.inf, 0.0]))


def test_reward_sums_are_left_to_right_on_every_python():
    from vortex_env.envs.reward import plain_sum

    # Python 3.12's sum() of floats is compensated: it gives 1.0000000000000002 here
    assert plain_sum([1.0, 1e-16, 1e-16]) == 1.0


def test_the_observation_space_has_the_observation_tables_size():
    from vortex_env.envs import observation as O

    env = gym.make("vortex_env:VortexSawtooth-v0")
    assert env.observation_space.shape == (O.SIZE,)
