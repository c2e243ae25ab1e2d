"""The Gymnasium and stable-baselines3 contracts of both env ids."""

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
def test_spaces_and_info_keys(env_id):
    env = gym.make(env_id)
    assert env.observation_space.shape == (SIZE,) and env.observation_space.dtype == np.float32
    assert env.action_space.shape == (2,)
    assert gym.make(env_id, adhesion="agent").action_space.shape == (3,)
    _, info = env.reset(seed=0)
    for key in INFO_KEYS:
        assert key in info, key
    _, _, _, _, info = env.step(env.action_space.sample())
    assert set(info["rewards"]) >= {"tracking", "heading", "coverage", "terminal"}


def test_registration_defaults_to_the_paper_scenarios():
    saw = gym.make("vortex_env:VortexSawtooth-v0").unwrapped
    pulse = gym.make("vortex_env:VortexPulse-v0").unwrapped
    assert saw.scenario == vortex_env.SCENARIOS["paper-sawtooth-ceiling"]
    assert pulse.scenario == vortex_env.SCENARIOS["paper-pulse-floor"]
    assert {"paper-sawtooth-ceiling", "paper-pulse-floor", "wall-sawtooth",
            "wall-pulse"} <= set(vortex_env.SCENARIOS)


def test_unknown_kwarg_and_option_are_named():
    with pytest.raises(ValueError, match="inclinaton_deg.*inclination_deg"):
        gym.make("vortex_env:VortexSawtooth-v0", inclinaton_deg=90)
    with pytest.raises(ValueError, match="'bogus'. Valid: .*'randomization'.*'render_mode'"):
        gym.make("vortex_env:VortexSawtooth-v0", bogus=1)  # the env's own keywords listed too
    with pytest.raises(ValueError, match="scenario"):
        gym.make("vortex_env:VortexSawtooth-v0", scenario="moon")
    env = gym.make("vortex_env:VortexSawtooth-v0")
    with pytest.raises(ValueError, match="colour"):
        env.reset(options={"colour": 1})
    with pytest.raises(ValueError, match="inclination_deg"):
        gym.make("vortex_env:VortexSawtooth-v0", inclination_deg=200)


def test_reset_options_change_the_scenario():
    env = gym.make("vortex_env:VortexSawtooth-v0")
    _, info = env.reset(seed=0, options={"scenario": "wall-sawtooth"})
    assert env.unwrapped.scenario.inclination_deg == 90.0
    assert info["adhesion_ref"] > 50.0  # wall: (m g / mu) * 1.66 = 60 N
    _, info = env.reset(seed=0, options={"inclination_deg": 45.0})
    assert env.unwrapped.scenario.inclination_deg == 45.0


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
    env = gym.make("vortex_env:VortexSawtooth-v0")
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
    env = gym.make("vortex_env:VortexSawtooth-v0")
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


def test_pickle_round_trip_and_vector_envs():
    env = gym.make("vortex_env:VortexPulse-v0")
    env.reset(seed=1)
    for dumps, loads in ((pickle.dumps, pickle.loads), (cloudpickle.dumps, cloudpickle.loads)):
        clone = loads(dumps(env))
        o1, _ = env.reset(seed=5)
        o2, _ = clone.reset(seed=5)
        assert np.array_equal(o1, o2)
    env = gym.make("vortex_env:VortexPulse-v0", render_mode="rgb_array")
    env.reset(seed=1)
    frame = env.render()
    clone = pickle.loads(pickle.dumps(env))  # the renderer (pygame surfaces) is not copied
    clone.reset(seed=1)
    assert np.array_equal(clone.render(), frame)
    for mode in ("sync", "async"):
        venv = gym.make_vec("vortex_env:VortexSawtooth-v0", num_envs=2, vectorization_mode=mode)
        obs, _ = venv.reset(seed=0)
        assert obs.shape == (2, SIZE)
        obs, rew, term, trunc, _ = venv.step(np.zeros((2, 2), dtype=np.float32))
        assert obs.shape == (2, SIZE) and rew.shape == (2,)
        venv.close()


def test_random_actions_stay_in_the_observation_space():
    env = gym.make("vortex_env:VortexSawtooth-v0", scenario="wall-pulse")
    obs, _ = env.reset(seed=0)
    for _ in range(2000):
        obs, r, term, trunc, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs) and np.isfinite(r)
        if term or trunc:
            obs, _ = env.reset()


def test_a_rejected_seed_changes_nothing_and_numpy_seeds_work():
    env = gym.make("vortex_env:VortexSawtooth-v0")
    first = env.reset(seed=0)[0]
    for bad in (-5, "a", 1.5):
        with pytest.raises(ValueError, match="seed=.* must be an int >= 0"):
            env.reset(seed=bad, options={"scenario": "paper-pulse-floor"})
    assert env.unwrapped.scenario.path == "sawtooth"  # the options were not applied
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
    for seed in range(60):  # a light draw used to break edf_mass < mass in some resets
        _, info = env.reset(seed=seed)
        assert 0.1 * 2.21 <= info["randomized"]["mass"] <= 1.9 * 2.21


def test_wrong_types_of_make_arguments_are_named():
    for kw, match in (({"scenario": ["wall-pulse"]}, "scenario=.* must be a preset name"),
                      ({"obstacles": 5}, "obstacles=5 must be a sequence of dicts"),
                      ({"path_kind": "zigzag"}, "path_kind='zigzag'; choose one of")):
        with pytest.raises(ValueError, match=match):
            vortex_env.envs.VortexClimbEnv(**kw)
