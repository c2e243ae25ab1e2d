"""The training-side reference-state initialisation: ``rsi_prob`` of the training resets start
part-way along the path (``ScenarioMix``), drawn by the mix's seeded generator; the evaluation
envs never do."""

import numpy as np
import pytest

from train.algorithms import DEFAULT_MIX, ScenarioMix, make_env_fn
from train.recipes import EVERY_STEP_HYPERPARAMS, HYPERPARAMS_DIR, load_hyperparams, start_mix


class _Spy(ScenarioMix):
    """Records the start option of every reset it passes on."""

    def reset(self, **kwargs):
        obs, info = super().reset(**kwargs)
        self.starts = getattr(self, "starts", []) + [info.get("start_index")]
        return obs, info


def _mix(prob, kind="random", seed=0, n=40):
    env = make_env_fn(("paper-sawtooth-ceiling",), env_kwargs={"area_length": 0.1})()
    spy = _Spy(env.env, ("paper-sawtooth-ceiling",), start_prob=prob, start_kind=kind,
               overrides={"area_length": 0.1})
    spy.reset(seed=seed)
    for _ in range(n - 1):
        spy.reset()
    return spy


def test_the_fraction_of_drawn_starts_follows_rsi_prob():
    starts = _mix(0.8).starts
    drawn = sum(s is not None for s in starts)
    # 40 Bernoulli(0.8) draws: 32 expected, [24, 38] holds with probability > 0.999
    assert 24 <= drawn <= 38
    assert sum(s is not None for s in _mix(0.0).starts) == 0
    assert all(s is not None for s in _mix(1.0).starts)


def test_the_same_seed_draws_the_same_starts():
    assert _mix(0.5, seed=3).starts == _mix(0.5, seed=3).starts
    assert _mix(0.5, seed=3).starts != _mix(0.5, seed=4).starts


def test_corner_starts_come_from_the_corner_pool():
    from vortex_env.envs.start import corner_points

    spy = _mix(1.0, "corner", n=10)
    pool = set(corner_points(spy.unwrapped.task).tolist())
    assert set(spy.starts) <= pool


@pytest.mark.slow
def test_rsi_hyperparameters_reach_the_training_envs_only(tmp_path):
    f = tmp_path / "hp.yaml"
    f.write_text("default:\n  rsi_prob: 1.0\n  rsi_start: segment\n")
    hp = load_hyperparams("ppo", path=f)
    assert start_mix(hp) == (1.0, "segment", None, None)
    assert start_mix(load_hyperparams("ppo", path=EVERY_STEP_HYPERPARAMS)) is None  # off there
    assert start_mix(load_hyperparams("ppo")) == (0.3, "corner", None, None)  # the main one
    assert start_mix(load_hyperparams("ppo", path=HYPERPARAMS_DIR / "ppo_no_corner.yaml")) is None
    from vortex_env.envs.start import segment_starts

    env = make_env_fn(DEFAULT_MIX, start=start_mix(hp))()
    for seed in range(3):
        _, info = env.reset(seed=seed)
        assert info["start_index"] in set(segment_starts(env.unwrapped.task).tolist())
        assert env.unwrapped.task.idx == info["start_index"]
    evaluation = make_env_fn(DEFAULT_MIX, cycle=True, episode_seed=10_000)()
    _, info = evaluation.reset(seed=0)
    assert "start_index" not in info and evaluation.unwrapped.task.idx == 0


def test_bad_rsi_arguments_are_named():
    env = make_env_fn(("paper-pulse-floor",))()
    with pytest.raises(ValueError, match=r"rsi_prob=1.2 is out of range; allowed \[0, 1\]"):
        ScenarioMix(env.env, ("paper-pulse-floor",), start_prob=1.2)
    with pytest.raises(ValueError, match="rsi_start='begin'; allowed one of"):
        ScenarioMix(env.env, ("paper-pulse-floor",), start_prob=0.5, start_kind="begin")
    assert np.isfinite(env.reset(seed=0)[0]).all()


def test_rsi_yaw_jitter_widens_the_drawn_starts_heading(tmp_path):
    """With ``rsi_yaw_jitter: 0.5`` the drawn starts face their segment within 0.5 rad, and
    some further off than the env's default 0.05; the same seed, the same headings."""
    import math

    f = tmp_path / "hp.yaml"
    f.write_text("default:\n  rsi_prob: 1.0\n  rsi_start: corner\n  rsi_yaw_jitter: 0.5\n")
    start = start_mix(load_hyperparams("ppo", path=f))
    assert start == (1.0, "corner", 0.5, None)

    def offsets(seed: int) -> list[float]:
        env = make_env_fn(("wall-pulse",), start=start)()
        out = []
        for k in range(8):
            _, info = env.reset(seed=seed if k == 0 else None)
            v = env.unwrapped.task.view
            out.append((info["yaw"] - v.seg_heading[v.seg[info["start_index"]]] + math.pi)
                       % (2 * math.pi) - math.pi)
        return out

    first = offsets(0)
    assert all(abs(e) <= 0.5 + 1e-9 for e in first)
    assert max(abs(e) for e in first) > 0.05  # wider than the default jitter
    assert offsets(0) == first
    f.write_text("default:\n  rsi_prob: 1.0\n  rsi_yaw_jitter: 0.7\n")
    with pytest.raises(ValueError, match=r"rsi_yaw_jitter=0.7 is out of range; allowed \[0, 0.5\]"):
        load_hyperparams("ppo", path=f)


def test_the_training_envs_say_at_an_episodes_end_whether_it_was_completed():
    """``info["is_success"]`` (SB3's ``EvalCallback`` reads it): True at a completed path's
    last step, False at a lost one's, absent before the end."""
    from baselines import PIDPolicy

    env = make_env_fn(("paper-sawtooth-ceiling",), env_kwargs={"area_length": 0.05})()
    pid = PIDPolicy(env)
    obs, _ = env.reset(seed=0)
    infos = []
    while True:
        obs, _, terminated, truncated, info = env.step(pid.predict(obs, deterministic=True)[0])
        infos.append(info)
        if terminated or truncated:
            break
    assert info["termination_reason"] == "completed" and info["is_success"] is True
    assert all("is_success" not in i for i in infos[:-1])
    env.reset(seed=0)
    while True:  # driving straight on: the path turns away and is lost
        *_, terminated, truncated, info = env.step(np.array([0.5, 0.5], dtype=np.float32))
        if terminated or truncated:
            break
    assert info["termination_reason"] != "completed" and info["is_success"] is False


def test_a_narrowing_jitter_goes_linearly_from_its_start_to_its_end():
    """``YawJitterSchedule``: 0.5 -> 0.05 rad over 1,000 decisions is 0.275 at 500 (half-way:
    0.5 - 0.45 / 2), 0.05 at 1,000 and stays there."""
    from train.callbacks import YawJitterSchedule

    s = YawJitterSchedule(0.5, 0.05, 1000)
    assert s.value(0) == 0.5
    assert s.value(500) == pytest.approx(0.275, abs=1e-12)
    assert s.value(1000) == pytest.approx(0.05, abs=1e-12)
    assert s.value(10_000) == pytest.approx(0.05, abs=1e-12)


def test_a_narrowing_jitter_needs_its_keys_and_ranges(tmp_path):
    from train.recipes import yaw_jitter_schedule

    f = tmp_path / "hp.yaml"
    f.write_text("default:\n  rsi_prob: 0.5\n  rsi_yaw_jitter: 0.5\n  rsi_yaw_jitter_end: 0.1\n"
                 "  rsi_yaw_anneal_steps: 2000\n")
    assert yaw_jitter_schedule(load_hyperparams("ppo", path=f)) == (0.5, 0.1, 2000)
    f.write_text("default:\n  rsi_prob: 0.5\n  rsi_yaw_jitter_end: 0.1\n")
    with pytest.raises(ValueError, match="needs rsi_yaw_jitter, rsi_yaw_anneal_steps set too"):
        load_hyperparams("ppo", path=f)
    f.write_text("default:\n  rsi_yaw_jitter: 0.5\n  rsi_yaw_jitter_end: 0.1\n"
                 "  rsi_yaw_anneal_steps: 10\n")
    with pytest.raises(ValueError, match="needs rsi_prob set too"):
        load_hyperparams("ppo", path=f)
    f.write_text("default:\n  rsi_prob: 0.5\n  rsi_yaw_jitter: 0.5\n  rsi_yaw_jitter_end: 0.6\n"
                 "  rsi_yaw_anneal_steps: 10\n")
    with pytest.raises(ValueError, match=r"rsi_yaw_jitter_end=0.6 is out of range; allowed "
                                         r"\[0, 0.5\]"):
        load_hyperparams("ppo", path=f)
    f.write_text("default:\n  rsi_prob: 0.5\n  rsi_yaw_jitter: 0.5\n  rsi_yaw_jitter_end: 0.1\n"
                 "  rsi_yaw_anneal_steps: 0\n")
    with pytest.raises(ValueError, match="rsi_yaw_anneal_steps=0 must be an integer >= 1"):
        load_hyperparams("ppo", path=f)
    assert yaw_jitter_schedule({"rsi_prob": 0.5, "rsi_yaw_jitter": 0.5}) is None


def test_rsi_lag_starts_the_training_envs_behind_p_ref(tmp_path):
    """``rsi_lag: 0.1``: the drawn starts put the robot up to 0.1 m behind p_ref (the tracking
    error at the reset), some of them more than a centimetre; above the env's 0.2 m: an error
    naming the key and the range."""
    f = tmp_path / "hp.yaml"
    f.write_text("default:\n  rsi_prob: 1.0\n  rsi_start: corner\n  rsi_lag: 0.1\n")
    start = start_mix(load_hyperparams("ppo", path=f))
    assert start == (1.0, "corner", None, 0.1)
    env = make_env_fn(("wall-pulse",), start=start)()
    errors = [env.reset(seed=s)[1]["tracking_error"] for s in range(6)]
    assert max(errors) <= 0.1 + 0.005 * 2**0.5  # the lag, and the default 5 mm jitter in x, y
    assert max(errors) > 0.01
    f.write_text("default:\n  rsi_prob: 1.0\n  rsi_lag: 0.25\n")
    with pytest.raises(ValueError, match=r"rsi_lag=0.25 is out of range; allowed \[0, 0.2\]"):
        load_hyperparams("ppo", path=f)


def test_the_mix_takes_a_new_jitter_from_the_next_reset_on():
    """``set_start_yaw_jitter(0)``: the next drawn start faces its segment exactly (the 0.5 rad
    jitter the mix was made with gives a non-zero offset on this seed); out of range: an
    error, and the jitter it had stays."""
    env = make_env_fn(("wall-pulse",), start=(1.0, "corner", 0.5, None))()
    mix = env.get_wrapper_attr("set_start_yaw_jitter").__self__
    _, info = env.reset(seed=3)
    v = env.unwrapped.task.view
    assert abs(info["yaw"] - v.seg_heading[v.seg[info["start_index"]]]) > 1e-3
    env.get_wrapper_attr("set_start_yaw_jitter")(0.0)
    _, info = env.reset()
    assert info["yaw"] == pytest.approx(v.seg_heading[v.seg[info["start_index"]]], abs=1e-12)
    with pytest.raises(ValueError, match=r"start_yaw_jitter=0.7 is out of range; allowed "
                                         r"\[0, 0.5\] rad"):
        mix.set_start_yaw_jitter(0.7)
    assert mix.start_yaw_jitter == 0.0


@pytest.mark.slow
def test_the_schedule_reaches_the_training_envs_at_each_rollout():
    """A PPO of 2 envs x 32 decisions per rollout with 0.5 -> 0.1 rad over 128 decisions:
    rollouts start at 0 and 64 decisions, so after learning 128 the envs hold 0.3 rad."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env

    from train.callbacks import YawJitterSchedule

    fn = make_env_fn(("wall-pulse",), start=(1.0, "corner", 0.5), repeat=4)
    venv = make_vec_env(fn, n_envs=2, seed=0)
    model = PPO("MlpPolicy", venv, n_steps=32, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(128, callback=YawJitterSchedule(0.5, 0.1, 128))
    assert venv.get_attr("start_yaw_jitter") == pytest.approx([0.3, 0.3], abs=1e-12)
