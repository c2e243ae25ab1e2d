"""Action repeat (``train.action_repeat``): the training wrapper applies an action for k control
steps and sums their rewards; the policy side holds a model's action for the same k steps, so
that a model acts in ``evaluate`` as it did in training; the key is checked and recorded."""

import json

import numpy as np
import pytest

from train.__main__ import main
from train.action_repeat import ActionRepeat, RepeatPolicy
from train.evaluate import make_env, rollout
from train.policies import load_model
from train.recipes import load_hyperparams


def test_wrapper_steps_k_times_and_sums_the_rewards():
    a = np.array([0.5, 0.4], dtype=np.float32)
    raw = make_env("paper-pulse-floor")
    raw.reset(seed=3)
    for _ in range(3):
        raw.step(a)
    obs3 = raw.step(a)[0]  # the 4th step's observation
    env = ActionRepeat(make_env("paper-pulse-floor"), 4)
    env.reset(seed=3)
    obs, reward, terminated, truncated, info = env.step(a)
    assert info["repeated_steps"] == 4
    assert info["time"] == pytest.approx(4 * 0.02)  # four control periods of 0.02 s
    np.testing.assert_array_equal(obs, obs3)
    raw.reset(seed=3)
    total = sum(raw.step(a)[1] for _ in range(4))
    assert reward == pytest.approx(total, rel=1e-12)
    assert not (terminated or truncated)


def test_wrapper_stops_at_the_step_that_ends_the_episode():
    env = ActionRepeat(make_env("paper-pulse-floor", max_episode_steps=6), 4)
    env.reset(seed=0)
    a = np.zeros(2, dtype=np.float32)
    *_, info = env.step(a)
    assert info["repeated_steps"] == 4
    _, _, _, truncated, info = env.step(a)
    assert truncated and info["repeated_steps"] == 2  # the time limit at control step 6


class _Counter:
    """An inner policy whose k-th answer is the action [k, -k]."""

    def __init__(self):
        self.calls, self.starts = 0, []

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        self.starts.append(bool(np.any(episode_start)))
        self.calls += 1
        return np.array([self.calls, -self.calls], dtype=np.float32), state


def test_policy_asks_every_kth_step_and_at_an_episode_start():
    inner = _Counter()
    policy = RepeatPolicy(inner, 3)
    obs = np.zeros(28, dtype=np.float32)
    firsts = []
    for step in range(7):
        start = np.array([step == 0])
        firsts.append(policy.predict(obs, episode_start=start)[0][0])
    assert firsts == [1, 1, 1, 2, 2, 2, 3]  # decisions at steps 0, 3, 6
    assert policy.predict(obs, episode_start=np.array([True]))[0][0] == 4  # a new episode
    assert inner.starts == [True, False, False, True]


def test_action_repeat_key_is_checked(tmp_path):
    f = tmp_path / "hp.yaml"
    for text, match in (("action_repeat: 0", "action_repeat=0 must be an integer >= 1"),
                        ("action_repeat: 9", r"action_repeat=9 is out of range; allowed \[1, 8\]"),
                        ("action_repeat: 2.0", "action_repeat=2.0 must be an integer"),
                        ("use_sde: 1", "use_sde=1 must be true or false"),
                        ("sde_sample_freq: -2", "sde_sample_freq=-2 must be an integer >= -1")):
        f.write_text(f"default:\n  {text}\n")
        with pytest.raises(ValueError, match=match):
            load_hyperparams("ppo", path=f)
    f.write_text("default:\n  action_repeat: 2\n")
    with pytest.raises(ValueError, match="action_repeat is not for residual"):
        load_hyperparams("residual", path=f)


@pytest.mark.slow
def test_model_trained_with_repeat_records_it_and_holds_its_actions(tmp_path, tiny_hp):
    hp = tmp_path / "rep.yaml"
    hp.write_text(open(tiny_hp("ppo")).read() + "  action_repeat: 3\n  use_sde: true\n")
    main(["train", "--algo", "ppo", "--timesteps", "128", "--hyperparams", str(hp), "--out",
          str(tmp_path), "--name", "rep", "--eval-freq", "0", "--checkpoint-freq", "0",
          "--no-progress", "--scenario", "paper-pulse-floor"])
    record = json.loads((tmp_path / "rep" / "model.json").read_text())
    assert record["action_repeat"] == 3
    assert record["timesteps"] == 128  # decisions: 384 control steps
    env = make_env("paper-pulse-floor", max_episode_steps=30)
    policy = load_model(tmp_path / "rep" / "model.zip", env)
    assert isinstance(policy, RepeatPolicy) and policy.repeat == 3
    taken = []

    class Recording:  # the actions the held policy returns to the episode loop
        def predict(self, obs, **kwargs):
            action, state = policy.predict(obs, **kwargs)
            taken.append(np.array(action))
            return action, state

    rollout(env, Recording(), seed=0)
    wheels = np.array(taken)
    assert len(wheels) == 30
    for k in range(0, 30, 3):  # each decision held for 3 control steps
        np.testing.assert_array_equal(wheels[k:k + 3], np.repeat(wheels[k:k + 1], 3, axis=0))
    assert not np.array_equal(wheels[0], wheels[3])  # and a new one after them

