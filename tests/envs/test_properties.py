"""Property tests: valid configs and any actions give bounded observations and finite rewards;
invalid configs always raise ValueError, never anything else."""

import math

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

# derandomize: the same examples on every run, so a failure found once reproduces
SETTINGS = settings(max_examples=12, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


@st.composite
def valid_kwargs(draw):
    zeta = draw(st.sampled_from([0.05, 0.1, 0.2, 0.3]))
    n = draw(st.integers(1, 3))
    kw = {
        "scenario": draw(st.sampled_from(["paper-sawtooth-ceiling", "paper-pulse-floor",
                                          "wall-sawtooth", "wall-pulse"])),
        "inclination_deg": draw(st.floats(0.0, 180.0)),
        "area_yaw_deg": draw(st.floats(-180.0, 180.0)),
        "area_length": draw(st.floats(0.2, 1.5)),
        "area_width": zeta * n,
        "zeta": zeta,
        "p_offset": draw(st.floats(0.125, 0.4)),
        "s_offset": draw(st.floats(0.25, 0.5)),
        "tether": draw(st.sampled_from(["none", "lumped", "chain"])),
        "randomize": draw(st.booleans()),
        "reference": draw(st.sampled_from(["time", "progress"])),
    }
    if draw(st.booleans()):  # one obstacle 0.5 m below the area (area frame), off every waypoint
        yaw = math.radians(kw["area_yaw_deg"])
        lx, ly = kw["area_length"] / 2, -0.5
        center = (math.cos(yaw) * lx - math.sin(yaw) * ly, math.sin(yaw) * lx + math.cos(yaw) * ly)
        kw["obstacles"] = [{"type": "circle", "center": center, "radius": 0.05}]
    return kw


@SETTINGS
@given(kw=valid_kwargs(), actions=st.lists(
    st.tuples(st.floats(-3, 3), st.floats(-3, 3)), min_size=5, max_size=40),
    seed=st.integers(0, 2**16))
def test_valid_configs_and_actions_stay_bounded(kw, actions, seed):
    env = gym.make("vortex_env:VortexSawtooth-v0", **kw)
    obs, _ = env.reset(seed=seed)
    assert env.observation_space.contains(obs)
    _assert_raw_observation_in_bounds(env)
    for a in actions:
        obs, r, term, trunc, info = env.step(np.array(a, dtype=np.float32))
        assert env.observation_space.contains(obs)
        _assert_raw_observation_in_bounds(env)
        assert math.isfinite(r) and all(math.isfinite(v) for v in info["rewards"].values())
        assert -math.pi / 2 <= info["heading_error"] <= math.pi / 2
        if term or trunc:
            obs, _ = env.reset()
            _assert_raw_observation_in_bounds(env)


def _assert_raw_observation_in_bounds(env):
    """``obs`` is clipped to the space, so ``contains(obs)`` cannot fail on a value out of
    range: check the unclipped list. Entries 0-7 (positions, clipped to +-R by design) need
    only be finite; 8-27 must lie in their documented ranges unclipped."""
    raw = np.array(env.unwrapped._obs_list, dtype=np.float64)
    assert np.all(np.isfinite(raw)), raw
    lo = env.observation_space.low.astype(np.float64)
    hi = env.observation_space.high.astype(np.float64)
    out = np.flatnonzero((raw[8:] < lo[8:]) | (raw[8:] > hi[8:])) + 8
    assert out.size == 0, {int(i): raw[i] for i in out}


INVALID = [
    {"inclination_deg": -1.0}, {"inclination_deg": 180.5}, {"inclination_deg": float("nan")},
    {"zeta": 0.0}, {"zeta": 0.5, "area_width": 0.1}, {"area_width": 0.12, "zeta": 0.05},
    {"area_length": -0.6}, {"p_offset": 0.05}, {"s_offset": 0.1, "scenario": "wall-sawtooth"},
    {"tether": "rope"},
    {"adhesion": "manual"}, {"reference": "space"}, {"v_scan": 0.0}, {"pause": 0.01},
    {"randomize": "yes"}, {"obstacles": [{"type": "star"}]}, {"obstacles": "rock"},
    {"obstacles": [{"type": "circle", "center": (0.0, 0.025), "radius": 0.05}]},  # on A1
    {"inclinaton_deg": 90}, {"scenario": "moon"}, {"area_origin": (0.0,)},
    {"physics": {"robot": {"mass": 0}}}, {"reward": {"tracking": -1}}, {"task": {"lost": 1}},
]


@SETTINGS
@given(bad=st.sampled_from(INVALID), good=valid_kwargs())
def test_invalid_configs_raise_value_error(bad, good):
    kw = {**good, **bad}
    if "area_width" not in bad and "zeta" in bad:
        kw.pop("area_width")
    try:
        gym.make("vortex_env:VortexSawtooth-v0", **kw).reset(seed=0)
    except ValueError:
        return
    raise AssertionError(f"no ValueError for {bad}")


def test_numerical_guard_ends_the_episode_with_a_finite_observation():
    import pytest

    env = gym.make("vortex_env:VortexPulse-v0", fidelity="ideal")
    env.reset(seed=0)
    tether = env.unwrapped.world.tether
    update = tether.update

    def broken(world, dt):  # a model bug: the tether's force becomes NaN
        update(world, dt)
        tether.pull = (float("nan"), 0.0)

    tether.update = broken
    with pytest.warns(RuntimeWarning, match="non-finite"):
        obs, r, term, trunc, info = env.step(np.zeros(2, dtype=np.float32))
    assert term and info["termination_reason"] == "numerical"
    assert np.all(np.isfinite(obs)) and math.isfinite(r)


def test_penetration_counts_as_numerical():
    import pytest

    ob = [{"type": "circle", "center": (1.0, -0.4), "radius": 0.05}]
    env = gym.make("vortex_env:VortexPulse-v0", fidelity="ideal", obstacles=ob)
    env.reset(seed=0)
    env.unwrapped.world.robot.body.position = (1.0, -0.4)  # teleported into the obstacle
    with pytest.warns(RuntimeWarning, match="penetrates"):
        _, _, term, _, info = env.step(np.zeros(2, dtype=np.float32))
    assert term and info["termination_reason"] == "numerical"


def test_losing_grip_on_a_wall_is_lost_path_not_numerical():
    import warnings

    from vortex_env.envs.episode import speed_limit

    # 10 x 0.18 m/s + 2 x sqrt(2 g d) on a 3 m x 4 m panel (d = 5 m): 1.8 + 2 x 9.905 m/s
    assert speed_limit(0.18, -9.81, (0.0, 0.0, 3.0, 4.0)) == pytest.approx(21.61, abs=0.01)
    env = gym.make("vortex_env:VortexPulse-v0", fidelity="ideal", scenario="wall-pulse",
                   adhesion="agent")
    env.reset(seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "numerical" warning: the slide is physics
        for _ in range(500):  # fan off: the robot slides down the wall faster than it drives
            _, _, term, trunc, info = env.step(np.array([0.0, 0.0, -1.0], dtype=np.float32))
            if term or trunc:
                break
    assert term and info["termination_reason"] == "lost_path"
