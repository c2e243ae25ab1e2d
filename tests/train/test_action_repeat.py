"""Action repeat (``train.action_repeat``): the training wrapper applies an action for k control
steps and sums their rewards; the policy side holds a model's action for the same k steps, so
that a model acts in ``evaluate`` as it did in training; the key is checked and recorded; a spec
``MODEL@N`` runs a model deciding every N control steps instead."""

import json

import numpy as np
import pytest

from train.__main__ import main, policy_names
from train.action_repeat import ActionRepeat, RepeatPolicy, split_decision_rate
from train.evaluate import make_env, rollout
from train.memory import MemoryPolicy
from train.policies import check_policy, load_model, make_policy_factory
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



@pytest.mark.parametrize("spec, split", [
    ("ppo_default@1", ("ppo_default", 1)),
    ("runs/a/model.zip@12", ("runs/a/model.zip", 12)),
    ("runs/a@b/model.zip", ("runs/a@b/model.zip", None)),  # an @ inside a path: a path
    ("ppo_default@", ("ppo_default@", None)),
    ("pid", ("pid", None)),
])
def test_a_spec_splits_into_the_model_and_its_decision_rate(spec, split):
    assert split_decision_rate(spec) == split


def test_a_shipped_model_decides_as_its_spec_says():
    """``ppo_default`` was trained deciding every 4th control step: as it is, it holds its
    actions for 4 steps; ``@2`` for 2; ``@1`` asks the model on every step."""
    env = make_env("paper-sawtooth-ceiling", max_episode_steps=20)
    made = {spec: make_policy_factory(spec) for spec in
            ("ppo_default", "ppo_default@2", "ppo_default@1")}
    assert [name for name, _ in made.values()] == ["ppo_default", "ppo_default@2",
                                                   "ppo_default@1"]
    policies = {spec: factory(env) for spec, (_, factory) in made.items()}
    assert policies["ppo_default"].repeat == 4
    assert policies["ppo_default@2"].repeat == 2
    assert not isinstance(policies["ppo_default@1"], RepeatPolicy)
    assert [n for n, _ in policy_names(["ppo_default", "ppo_default@1"])] == [
        "ppo_default", "ppo_default@1"]


@pytest.mark.parametrize("spec, match", [
    ("pid@4", "--policy 'pid@4': @N sets a learned model's decision rate; 'pid' decides on "
              "every control step"),
    ("ppo_default@0", r"--policy 'ppo_default@0': N=0 is out of range; allowed an integer in "
                      r"\[1, 8\]"),
    ("ppo_default@9", r"N=9 is out of range"),
    ("no_such_model@1", "no such model file, nor a shipped model's name"),
])
def test_a_bad_decision_rate_is_named(spec, match):
    with pytest.raises(ValueError, match=match):
        check_policy(spec)
    with pytest.raises(ValueError, match=match.replace("--policy", "policy")):
        make_policy_factory(spec)  # the Python API's path: the same message


@pytest.mark.slow
def test_a_memory_model_at_another_rate_integrates_over_its_own_decision_period(tmp_path,
                                                                                tiny_hp):
    """The cross-track integral of a model trained at 3 control steps per decision, run at
    ``@1``, adds up over one control step per decision (0.02 s), not three."""
    hp = tmp_path / "mem.yaml"
    hp.write_text(open(tiny_hp("ppo")).read() + "  action_repeat: 3\n  memory_ct_integral_s: 3\n")
    main(["train", "--algo", "ppo", "--timesteps", "128", "--hyperparams", str(hp), "--out",
          str(tmp_path), "--name", "mem", "--eval-freq", "0", "--checkpoint-freq", "0",
          "--no-progress", "--scenario", "paper-sawtooth-ceiling"])
    env = make_env("paper-sawtooth-ceiling")
    control_dt = env.unwrapped.physics_cfg.sim.control_dt
    model = str(tmp_path / "mem" / "model.zip")
    as_trained = load_model(model, env)
    assert isinstance(as_trained, RepeatPolicy) and as_trained.repeat == 3
    assert as_trained.inner.features.dt == pytest.approx(3 * control_dt)
    every_step = make_policy_factory(model + "@1")[1](env)
    assert isinstance(every_step, MemoryPolicy)
    assert every_step.features.dt == pytest.approx(control_dt)
