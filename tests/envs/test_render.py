"""Rendering: rgb_array frames, headless human mode, what the frame reacts to."""

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("pygame")

import vortex_env  # noqa: E402, F401
from baselines import PIDPolicy  # noqa: E402
from vortex_env.envs import render as R  # noqa: E402


def _view(frame: np.ndarray) -> np.ndarray:
    """The panel-view part of a frame (no text)."""
    return frame[R.VIEW_TOP:R.VIEW_BOTTOM]


def _make(env_id: str = "vortex_env:VortexSawtooth-v0", **kwargs):
    kwargs.setdefault("fidelity", "ideal")  # no spin-up hold: the robot moves from step 1
    env = gym.make(env_id, render_mode="rgb_array", **kwargs)
    env.reset(seed=0)
    return env


def test_rgb_array_frame_is_a_writeable_contiguous_uint8_600x600x3_array():
    frame = _make().render()
    assert isinstance(frame, np.ndarray)
    assert frame.shape == (R.SIZE, R.SIZE, 3) == (600, 600, 3)
    assert frame.dtype == np.uint8
    assert frame.flags.writeable and frame.flags.c_contiguous


def test_the_frame_follows_the_robot():
    env = _make()
    first = env.render()
    obs, info = env.reset(seed=0)
    start = np.array(info["position"])
    policy = PIDPolicy(env)
    for k in range(300):
        obs, _, terminated, truncated, info = env.step(policy.predict(obs)[0])
        if k % 10 == 0:
            env.render()
        assert not (terminated or truncated)
    moved = float(np.hypot(*(np.array(info["position"]) - start)))
    assert moved > 0.05, moved
    later = env.render()
    changed = np.any(_view(later) != _view(first), axis=2)
    assert changed.sum() > 500  # robot, trail, reference, tether: not just the text
    env.close()


def test_frames_differ_between_the_two_envs():
    a = _make("vortex_env:VortexSawtooth-v0")
    b = _make("vortex_env:VortexPulse-v0")
    fa, fb = a.render(), b.render()
    differ = np.any(_view(fa) != _view(fb), axis=2).mean()
    assert differ > 0.05, differ
    a.close()
    b.close()


def test_reset_to_another_scenario_redraws_the_background():
    env = _make("vortex_env:VortexSawtooth-v0")
    env.render()
    env.reset(seed=0, options={"scenario": "paper-pulse-floor"})
    switched = env.render()
    fresh = _make("vortex_env:VortexPulse-v0").render()
    assert np.array_equal(switched, fresh)


def test_a_lifted_wheel_is_drawn():
    env = _make()
    env.step(np.zeros(2, dtype=np.float32))
    normal = env.render()
    robot = env.unwrapped.world.robot
    robot.wheel_loads[0] = -1.0
    assert robot.lifted[0]
    lifted = env.render()
    assert np.any(lifted != normal)


def test_each_tether_kind_is_drawn_differently():
    frames = {kind: _make(tether=kind).render() for kind in ("none", "lumped", "chain")}
    assert not np.array_equal(frames["none"], frames["lumped"])
    assert not np.array_equal(frames["lumped"], frames["chain"])


@pytest.mark.parametrize(("deg", "name"), [(0, "floor"), (180, "ceiling"), (90, "wall"),
                                           (45, "slope"), (135, "overhang")])
def test_surface_names(deg, name):
    assert R.surface_name(deg) == name


def test_floor_has_no_down_slope_arrow_but_a_wall_has():
    floor = _make("vortex_env:VortexPulse-v0", inclination_deg=0.0).render()
    wall = _make("vortex_env:VortexPulse-v0", inclination_deg=90.0).render()
    arrow = np.array(R.C["arrow"], dtype=np.uint8)
    # the arrow's shaft: a vertical run of arrow-coloured pixels near the panel's right edge
    assert np.all(wall == arrow, axis=2).sum() > np.all(floor == arrow, axis=2).sum() + 100


def test_human_mode_runs_headless(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    import pygame

    env = gym.make("vortex_env:VortexPulse-v0", render_mode="human")
    obs, _ = env.reset(seed=0)
    assert env.unwrapped._renderer is not None  # reset() draws the first frame
    policy = PIDPolicy(env)
    for _ in range(10):
        obs, *_ = env.step(policy.predict(obs)[0])  # step() draws in human mode
    renderer = env.unwrapped._renderer
    assert renderer is not None and renderer.window is not None
    assert pygame.display.get_init()
    assert env.render() is None
    window = pygame.surfarray.array3d(pygame.display.get_surface())
    assert len(np.unique(window.reshape(-1, 3), axis=0)) > 10  # something was drawn
    env.close()
    assert env.unwrapped._renderer is None
    assert not pygame.display.get_init()


def test_header_shows_integer_overrides_as_integers():
    from vortex_env.envs.render.hud import scenario_name

    env = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal", area_yaw_deg=30,
                   render_mode="rgb_array")
    assert scenario_name(env.unwrapped) == ("paper-sawtooth-ceiling (area_yaw_deg=30, "
                                            "fidelity=ideal)")
    env.close()


def test_the_last_frame_says_how_the_episode_ended():
    from vortex_env.envs.render.layout import INFO_TOP

    env = gym.make("vortex_env:VortexSawtooth-v0", fidelity="ideal", render_mode="rgb_array")
    frames = []
    for limit in (None, 1):  # the same first step, going on / truncated there
        env.reset(seed=0)
        if limit:
            env.unwrapped.max_steps = limit
        env.step(np.zeros(2, dtype=np.float32))
        frames.append(env.render())
    assert env.unwrapped._end_reason == "truncated"
    differ = np.any(frames[0] != frames[1], axis=2)
    rows = np.flatnonzero(differ.any(axis=1))
    assert rows.size and rows.min() >= INFO_TOP  # only the text panel: "ENDED: truncated"
    env.close()


def _pulse_frames(render_every: int, steps: int = 1500) -> np.ndarray:
    """The frame after ``steps`` PID steps of the floor pulse, rendered every ``render_every``
    steps on the way (0: only at reset and at the end)."""
    env = _make("vortex_env:VortexPulse-v0")
    obs, _ = env.reset(seed=0)
    policy = PIDPolicy(env)
    env.render()
    for k in range(steps):
        obs, *_ = env.step(policy.predict(obs)[0])
        if render_every and k % render_every == 0:
            env.render()
    frame = env.render()
    env.close()
    return frame


@pytest.fixture(scope="module")
def pulse_end_frame() -> np.ndarray:
    """The frame after 30 s of the PID on the floor pulse, rendered only at reset and there."""
    return _pulse_frames(0)


def test_one_frame_at_the_end_is_the_frame_of_rendering_on_the_way(pulse_end_frame):
    # the env records the trail and the chart samples every step, not only when drawn: one
    # render() after 30 s is the same frame, pixel for pixel, as rendering every step
    assert np.array_equal(pulse_end_frame, _pulse_frames(1))
    assert np.array_equal(pulse_end_frame, _pulse_frames(37))


def test_one_frame_at_the_end_shows_the_whole_trail(pulse_end_frame):
    trail = np.all(_view(pulse_end_frame) == R.C["trail"][:3], axis=2).sum()
    assert trail > 200, trail  # the path so far (much of it under the drawn scan lines)


def test_one_frame_at_the_end_shows_full_charts(pulse_end_frame):
    plot = pulse_end_frame[R.CHART_TOP + 20:R.CHART_TOP + R.CHART_H - 6]
    blue = np.all(plot == R.C["scan"], axis=2).sum()
    assert blue > 400, blue  # the two measured series (2 px wide, across both charts)
